"""The subcommands of ``tangent-unit``, in the order ``--help`` lists them, with their one-line
help.

Each command is the module ``tangent_unit.commands.<name>`` (``-`` written ``_``), with
``add_arguments(parser)`` and ``run(args)``. The command line imports a command's module, and
with it the work (NumPy, Amaranth, the models), only when that command is parsed: the list of
commands, their help lines and ``--version`` need none of them, so this module stays light.
"""

from tangent_unit.scenes.formats import suffixes_text

__all__ = ["HELP"]

#: Each command's one line of help (``--help``'s list, the command's description, the README's
#: table), in the order ``--help`` lists them.
HELP = {
    "config": "print a configuration as JSON (a starting point for a custom one) or the preset "
              "table",
    "model": ("run the bit-exact model on IN.npy (n, 6: ax ay az nx ny nz; in the asset's frame "
              "(n, 9): and c s w) and write OUT.npz"),
    "model-bench": "measure the bit-exact model's speed (vectors per second) for several variants",
    "rom": "write the R ROM as a contents file (hex for $readmemh, Intel mif, Xilinx coe)",
    "budget": ("the error bound per |Ny| band, term by term, beside the bit-exact model's "
               "measured error, and the operations per vector"),
    "stress": ("run the stress cases (pole, non-unit, extreme codes...) through the bit-exact "
               "model; the last line is the verdict (exit status 1 on FAIL)"),
    "verilog": ("export the unit as DIR/tangent_unit.v (lint-clean), DIR/tangent_unit_rom.hex, "
                "DIR/tangent_unit.json (ports, formats, latency, initiation interval), "
                "DIR/tangent_unit.vlt (Verilator -Wall waivers, each with its reason) and "
                "DIR/tangent_unit.core (FuseSoC: lint, sim and synthesis targets) with its "
                "self-checking Icarus bench, vectors from the bit-exact model and a cocotb "
                "bench"),
    "simulate": ("simulate the RTL on random unit vectors under random stalls and check every "
                 "output against the bit-exact model and the error budget"),
    "synth": ("place and route the unit on an FPGA (ice40-up5k, ecp5-25k, gowin-gw1nr9) in an "
              "out-of-context harness: resources, Fmax against the multiplier and ROM "
              "ceilings, units and vectors per second per chip (cached)"),
    "board": ("build a self-test bitstream for a board (icebreaker, ulx3s-25f, tangnano9k): an "
              "LFSR feeds the unit, a CRC-32 of its outputs is checked against the model's, "
              "PASS/FAIL LEDs and a heartbeat; DIR/selftest.bin, .bit or .fs and "
              "DIR/selftest-result.json (resources and Fmax of the real place and route; "
              "cached)"),
    "bench": ("run time against error for every preset: error per |Ny| band beside the floor, "
              "hardware from place and route, model and simulator speeds; a table, JSON and "
              "Pareto pictures"),
    "scene": (f"render a scene (built-in or a {suffixes_text()} file) the classic way and through "
              "a configuration (the whole frame through the RTL too, under Verilator, its build "
              "cached; `--rtl-sim amaranth`: a tile under Amaranth's simulator): pictures, an "
              "error heat map and DIR/scene.json"),
    "fit": (f"fit the unit to a scene (built-in or a {suffixes_text()} file): the cure its UVs "
            "need (the converted map or the asset's frame), the reference axis, the cheapest ROM "
            "and widths within an image-error budget against the classic picture, saved as a "
            "configuration"),
    "baseline": ("the classic baseline (3x3 TBN product, then the normalization): error per |Ny| "
                 "band against float64 beside its error bound, and its stress cases"),
    "mutate": ("plant each single-point bug of the datapath's source table in a copy of the "
               "tree, run the tests on it and report which test killed it, with the score"),
    "demo": ("the main job on a built-in default: Verilog and ROM of paper, the error budget and "
             "stress verdict, the barrel through paper and the best preset (the whole frame through "
             "the RTL too), a "
             "short benchmark with its Pareto picture, a waveform of Figure 2's schedule, and a "
             "one-page HTML report, in DIR (default out/demo)"),
}
