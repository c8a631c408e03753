"""The one interface every FPGA family plugs in through: :class:`Family`."""

from dataclasses import dataclass, field

__all__ = ["Family"]


@dataclass(frozen=True)
class Family:
    """What the flow knows of one FPGA family; the core asks it and never names a family.

    Parameters
    ----------
    name : str
        The family's name in :data:`~fpga.families.FPGA_FAMILIES` (a target's ``family``).
    title : str
        The family in the vendor's words (``"iCE40"``).
    targets : tuple of fpga.targets.Target
        Its devices, in the order ``--target`` lists them.
    synth : tuple of str
        The Yosys synthesis commands (``{top}`` stands for the top module).
    closed_synth : tuple of str or None
        The commands for a timing-closed unit, where they differ from ``synth``.
    soft_after : str or None
        The line of ``synth`` after which the multipliers that the DSP blocks cannot take
        are marked for logic; None where the script cannot say so.
    synth_version : int
        Bumped whenever ``synth`` changes; from 2 on it is part of the cache key (so that
        the results made before the field existed stay valid where ``synth`` is as it was).
    nextpnr : str
        The place-and-route launcher; ``package`` is the Python distribution that has it.
    package : str
    cells : dict, resource -> tuple of str
        Yosys cell types counted as each of :data:`~fpga.targets.RESOURCES` (a name ending
        in ``*`` is a prefix); the first of each is the name messages use.
    placed : dict, resource -> str
        nextpnr's utilization name of each resource.
    dsp_width : int
        The widest operand one DSP block multiplies (signed).
    carry_luts : int
        LUT4 positions one carry cell takes (0 where it sits beside a LUT4 of its own).
    dsp_registered : callable, parameters -> bool
        Whether a DSP cell with these parameters (Yosys's, as ints where they are bits)
        takes its operands from its own input registers and delivers its product from a
        register.
    packed_suffixes : tuple of str
        Regular expressions of what nextpnr appends to a cell's name when it packs it
        (removed where a critical path is told in words).
    packed_names : tuple of str
        Those of ``packed_suffixes`` behind which the Yosys cell's own name stands.
    cell_models : str or None
        Yosys's simulation models of every primitive the flow uses (a ``read_verilog``
        path); None where some primitive has none (no gate-level check on this family).
    model_defaults : tuple of str, or None
        How those models give an input port its default, a Verilog macro that Icarus 11
        cannot read: ``(prefix, off)``, the macro's name up to its kind (``1``, ``0`` or
        ``V(...)``) and the define that turns the defaults off (:mod:`fpga.netlist` ties the
        unconnected inputs itself); None where the models have none.
    board_synth_opts : dict, bool -> str
        Amaranth's ``synth_opts`` for a board build with DSP inference on (True) or off.
    build_tools : dict, environment variable -> YoWASP launcher
        What Amaranth's build script for this family runs (``YOSYS``, ``NEXTPNR_*``,
        ``*PACK``).
    bitstream : str
        The extension of the bitstream file its packer writes.
    placement_adds_cells : bool
        nextpnr's placement adds cells its packing log does not count (Gowin: a pass-through
        LUT4 before a flip-flop that no LUT4 feeds), so its final report may use more than the
        log says; False: the two agree.
    core_flow : str or None
        The Edalize flow of the exported FuseSoC core's synthesis target for this family's
        first device (``icestorm``, ``trellis``), which runs the flow's own synthesis script
        (:mod:`fpga.core`); None: the core has no synthesis target for the family.
    stock_synth : str or None
        The one Yosys command that flow runs as it comes (``{top}``: the top module), what
        :func:`fpga.core.stock_script` measures the core's own script against; None with no
        ``core_flow``.
    """

    name: str
    title: str
    targets: tuple
    synth: tuple
    closed_synth: tuple
    soft_after: str
    synth_version: int
    nextpnr: str
    package: str
    cells: dict = field(hash=False)
    placed: dict = field(hash=False)
    dsp_width: int
    carry_luts: int
    dsp_registered: object
    packed_suffixes: tuple
    packed_names: tuple
    cell_models: str
    model_defaults: tuple
    board_synth_opts: dict = field(hash=False)
    build_tools: dict = field(hash=False)
    bitstream: str
    placement_adds_cells: bool = False
    core_flow: str = None
    stock_synth: str = None
