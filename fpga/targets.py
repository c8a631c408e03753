"""The FPGA targets of ``tangent-unit synth``: one device of an FPGA family
(:mod:`fpga.families`), its nextpnr options and its capacity; the family gives the tools,
their scripts and the cell names that count each resource.
"""

from dataclasses import dataclass, field
from tangent_unit.registry import Registry
from .families import FPGA_FAMILIES

__all__ = ["Target", "TARGETS", "target", "RESOURCES"]

#: The resources counted for every target, in the order reports list them.
RESOURCES = ("dsp", "lut", "carry", "ff", "bram")


@dataclass(frozen=True)
class Target:
    """One FPGA target.

    Parameters
    ----------
    name : str
        What ``--target`` calls it.
    device : str
        The device in the vendor's words.
    family : str
        Its :data:`~fpga.families.FPGA_FAMILIES` entry (:attr:`fpga_family`), which gives
        ``synth``, ``closed_synth``, ``soft_after``, ``synth_version``, ``nextpnr``,
        ``package``, ``cells``, ``placed``, ``dsp_width`` and ``carry_luts``.
    nextpnr_args : tuple of str
        Device and package options of nextpnr.
    capacity : dict, resource -> int
        What the device holds; ``carry`` is absent where carries share the LUTs' cells.
    pnr_files : dict, file name -> str
        Files that ``nextpnr_args`` name, written beside the netlist of every placed design
        (the harness's pin constraints, where the device's nextpnr needs them).
    """

    name: str
    device: str
    family: str
    nextpnr_args: tuple
    capacity: dict = field(hash=False)
    pnr_files: dict = field(default_factory=dict, hash=False)

    @property
    def fpga_family(self):
        """The :class:`~fpga.families.Family` of the device."""
        return FPGA_FAMILIES.lookup(self.family)

    synth = property(lambda self: self.fpga_family.synth)
    closed_synth = property(lambda self: self.fpga_family.closed_synth)
    soft_after = property(lambda self: self.fpga_family.soft_after)
    synth_version = property(lambda self: self.fpga_family.synth_version)
    nextpnr = property(lambda self: self.fpga_family.nextpnr)
    package = property(lambda self: self.fpga_family.package)
    cells = property(lambda self: self.fpga_family.cells)
    placed = property(lambda self: self.fpga_family.placed)
    dsp_width = property(lambda self: self.fpga_family.dsp_width)
    carry_luts = property(lambda self: self.fpga_family.carry_luts)

    def script(self, *, closed=False, soft=()):
        """The synthesis commands for a unit (``closed``: its timing-closed form), with the
        multipliers whose source locations ``soft`` lists (Yosys's ``src`` attributes)
        built in logic rather than in DSP blocks.

        Raises
        ------
        ValueError
            ``soft`` is not empty on a target whose script cannot keep a multiplier off
            the DSP blocks.
        """
        lines = list(self.closed_synth if closed and self.closed_synth else self.synth)
        if soft:
            if self.soft_after not in lines:
                raise ValueError(f"target {self.name!r} cannot build a multiplier in logic; "
                                 f"{len(soft)} would have to be")
            at = lines.index(self.soft_after) + 1
            first, *rest = (f"a:src={src}" for src in soft)
            cells = first + "".join(f" {cell} %u" for cell in rest)
            lines.insert(at, f"chtype -set $__soft_mul t:$mul {cells} %i")
        return tuple(lines)

    @property
    def dsp_cell(self):
        """The DSP block's cell type, as overflow messages name it."""
        return self.cells["dsp"][0]

    def cell_name(self, resource):
        """The name a message uses for ``resource`` on this target."""
        return {"dsp": self.cells["dsp"][0], "bram": self.cells["bram"][0],
                "lut": "LUT4", "ff": "flip-flops", "carry": self.cells["carry"][0]}[resource]


#: Every family's devices, in the families' order.
TARGETS = Registry('target', loader=lambda: {t.name: t for f in FPGA_FAMILIES.values()
                                             for t in f.targets})


def target(name):
    """The :class:`Target` called ``name``.

    >>> target("ecp5-25k").dsp_cell
    'MULT18X18D'
    """
    return TARGETS.lookup(name)
