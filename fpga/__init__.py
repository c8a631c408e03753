"""The FPGA flow: the unit synthesized, placed and routed on real devices with the YoWASP
tools, in an out-of-context harness, beside the ceilings of the same flow; and the unit as a
self-testing bitstream for real boards, through Amaranth's own platform flow.

It sits above :mod:`rtl` and :mod:`models` and uses them only through their public API (the
Verilog export, the unit component, the model, the configuration), and :mod:`sim`'s stream
bench for the gate-level check of a synthesized netlist (:mod:`fpga.netlist`); only the
command line (and a benchmark) import it.
"""

from tangent_unit._lazy import lazy_exports

__all__ = ["synthesize", "RESULT_KEYS", "FLOW_VERSION", "MAX_SEED", "check_seed",
           "ceiling_shape", "tool_versions",
           "ToolError", "TOOL_TIMEOUT_S", "CACHE_ENV", "default_cache_dir",
           "Target", "TARGETS", "RESOURCES", "target", "Family", "FPGA_FAMILIES", "family",
           "Port", "MulShape", "harness_verilog", "multiplier_verilog", "rom_verilog",
           "build_board", "board_config", "check_clock", "DoesNotFit", "DEFAULT_VECTORS",
           "BOARDS", "Board", "BoardTop", "board", "SelfTest", "MAX_VECTORS"]

# Each name from its module, imported on first use (importing one module imports no other).
lazy_exports(__name__, {
    "._tools": ("ToolError", "TOOL_TIMEOUT_S"),
    ".cache": ("CACHE_ENV", "default_cache_dir"),
    ".flow": ("FLOW_VERSION", "MAX_SEED", "RESULT_KEYS", "check_seed", "ceiling_shape",
              "synthesize", "tool_versions"),
    ".harness": ("MulShape", "Port", "harness_verilog", "multiplier_verilog", "rom_verilog"),
    ".families": ("FPGA_FAMILIES", "Family", "family"),
    ".targets": ("RESOURCES", "TARGETS", "Target", "target"),
    ".boards": ("BOARDS", "Board", "BoardTop", "board"),
    ".bitstream": ("DEFAULT_VECTORS", "DoesNotFit", "board_config", "build_board",
                   "check_clock"),
    ".selftest": ("MAX_VECTORS", "SelfTest"),
})
