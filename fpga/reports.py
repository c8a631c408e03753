"""Reading what the tools wrote: Yosys ``stat -json``, the netlist JSON, nextpnr's
``--report`` JSON and its log.

Each reader takes the parsed JSON (or the log's text) and returns plain values, so the tests
can feed them small hand-written reports.
"""

import functools
import re

from .harness import MulShape

__all__ = ["module_cells", "count_resources", "multiplier_cells", "widest_shape",
           "placed_fmax", "placed_utilization", "critical_path", "dsp_registration",
           "log_errors", "log_utilisation"]


def module_cells(stat, module):
    """``{cell type: count}`` of ``module`` in Yosys ``stat -json`` output.

    Raises
    ------
    ValueError
        The module is not in the report.
    """
    modules = stat.get("modules", {})
    for name in (module, f"\\{module}"):
        if name in modules:
            return dict(modules[name]["num_cells_by_type"])
    raise ValueError(f"module {module!r} is not in the Yosys report; it has "
                     f"{', '.join(m.lstrip(chr(92)) for m in modules) or 'no modules'}")


def _matches(cell_type, patterns):
    return any(cell_type.startswith(p[:-1]) if p.endswith("*") else cell_type == p
               for p in patterns)


def count_resources(cells, target):
    """``{resource: count}`` of :data:`~fpga.targets.RESOURCES` from ``{cell type: count}``."""
    return {resource: sum(n for cell_type, n in cells.items() if _matches(cell_type, patterns))
            for resource, patterns in target.cells.items()}


def _param(value):
    """A Yosys JSON parameter: a bit string to int, other strings as they are."""
    if isinstance(value, int):
        return value
    if value and set(value) <= {"0", "1"}:
        return int(value, 2)
    return value


def multiplier_cells(netlist):
    """Every ``$mul`` cell of a Yosys netlist JSON: ``(src, shape)``, its source location
    (Yosys's ``src`` attribute, which names it in another run on the same Verilog) and its
    :class:`~fpga.harness.MulShape`."""
    cells = []
    for module in netlist["modules"].values():
        for cell in module["cells"].values():
            if cell["type"] == "$mul":
                p = {k: _param(v) for k, v in cell["parameters"].items()}
                cells.append((cell.get("attributes", {}).get("src", ""),
                              MulShape(p["A_WIDTH"], p["B_WIDTH"],
                                       bool(p["A_SIGNED"] and p["B_SIGNED"]))))
    return cells


def widest_shape(shapes):
    """The widest operand shape: the largest operand, then the largest other operand."""
    if not shapes:
        raise ValueError("the design has no multiplier ($mul cell) to take a ceiling from")
    return max(shapes, key=lambda s: (max(s.a_width, s.b_width), min(s.a_width, s.b_width),
                                      s.signed))


def placed_fmax(report):
    """The achieved frequency (MHz) of the one clock in a nextpnr report.

    Raises
    ------
    ValueError
        The report has no clock, or more than one.
    """
    clocks = report.get("fmax", {})
    if len(clocks) != 1:
        raise ValueError(f"the nextpnr report must time exactly one clock, not "
                         f"{len(clocks)} ({', '.join(clocks) or 'none'})")
    return float(next(iter(clocks.values()))["achieved"])


def placed_utilization(report, target):
    """``{resource: {"used", "available"}}`` of the target's placed resources."""
    util = report["utilization"]
    return {resource: dict(util[name]) for resource, name in target.placed.items()}


@functools.cache
def _packing_patterns():
    """What nextpnr appends to a cell's name when it packs it, any family's: ``(suffix,
    name)``, the suffixes removed from a name told in words, and those behind which the Yosys
    cell's own name stands."""
    from .families import FPGA_FAMILIES
    families = FPGA_FAMILIES.values()
    suffix = "|".join(p for f in families for p in f.packed_suffixes)
    name = "|".join(p for f in families for p in f.packed_names)
    return re.compile(f"({suffix})$"), re.compile(f"({name})$")


def _short(cell, prefix="dut."):
    """A placed cell's name without the packing suffixes; the design under test's cells
    without their ``prefix``, the harness's with ``harness.`` (where ``prefix`` is empty,
    every cell is the design's)."""
    if prefix:
        name = cell[len(prefix):] if cell.startswith(prefix) else f"harness.{cell}"
    else:
        name = cell
    return _packing_patterns()[0].sub("", name) or name


def _cell_types(netlist):
    return {name: cell["type"] for module in netlist["modules"].values()
            for name, cell in module["cells"].items()}


def critical_path(report, netlist, target, *, prefix="dut."):
    """The slowest register-to-register path of the clock, in words and numbers (the names
    of cells under ``prefix`` without it, the others as the harness's; an empty ``prefix``:
    every cell as it is named).

    Returns
    -------
    dict with "summary" (str: from which cell, through which hard blocks, to which cell),
    "from", "to" (cell names as nextpnr gives them), "through" (the DSP and block-RAM cells on
    the way), "delay_ns", "logic_ns", "routing_ns", "logic_steps"; None where the report has
    no register-to-register path
    """
    paths = [p for p in report.get("critical_paths", [])
             if p["from"].startswith("posedge") and p["to"].startswith("posedge")]
    if not paths:
        return None
    steps = paths[0]["path"]
    types = _cell_types(netlist)
    packed = _packing_patterns()[1]
    hard = set(target.cells["dsp"]) | set(target.cells["bram"])
    through = []
    for step in steps:
        if step["type"] != "logic":
            continue
        cell = step["from"]["cell"]
        found = types.get(cell) or types.get(packed.sub("", cell))
        if found in hard and (not through or through[-1][1] != cell):
            through.append((found, cell))
    logic = sum(s["delay"] for s in steps if s["type"] != "routing")
    routing = sum(s["delay"] for s in steps if s["type"] == "routing")
    source, sink = steps[0]["from"]["cell"], steps[-1]["to"]["cell"]

    def typed(cell):
        found = types.get(cell) or types.get(packed.sub("", cell))
        return f"{found} {_short(cell, prefix)}" if found else _short(cell, prefix)
    middle = "".join(f" -> {typed(cell)}" for _, cell in through)
    logic_steps = sum(1 for s in steps if s["type"] == "logic")
    summary = (f"{typed(source)}{middle} -> {typed(sink)}: {logic + routing:.1f} ns "
               f"({logic:.1f} logic, {routing:.1f} routing, {logic_steps} logic steps)")
    return {"summary": summary, "from": source, "to": sink,
            "through": [cell for _, cell in through], "delay_ns": round(logic + routing, 3),
            "logic_ns": round(logic, 3), "routing_ns": round(routing, 3),
            "logic_steps": logic_steps}


def dsp_registration(netlist, target, *, prefix=""):
    """``(registered, total)``: how many DSP cells whose name starts with ``prefix`` use their
    own input and output registers (as the target's family judges them)."""
    check = target.fpga_family.dsp_registered
    registered = total = 0
    for module in netlist["modules"].values():
        for name, cell in module["cells"].items():
            if cell["type"] == target.dsp_cell and name.startswith(prefix):
                total += 1
                params = {k: _param(v) for k, v in cell["parameters"].items()}
                registered += bool(check(params))
    return registered, total


_UTILISATION = re.compile(r"^Info:\s+(\w+):\s+(\d+)/\s*(\d+)", re.M)


def log_utilisation(text):
    """``{placed resource: (used, available)}`` from a nextpnr log's utilisation lines."""
    return {name: (int(used), int(available))
            for name, used, available in _UTILISATION.findall(text)}


def log_errors(text):
    """The ``ERROR:`` lines of a tool's log, without the prefix."""
    return [line.split("ERROR:", 1)[1].strip() for line in text.splitlines()
            if "ERROR:" in line]
