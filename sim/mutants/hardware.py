"""Planted bugs of the hardware's rooms beyond the datapath's arithmetic (see
:mod:`sim.mutants`): the timing-closed plan's stages and operand splits
(:mod:`rtl._dataflow`, :mod:`rtl.tangent_unit`), the export's sheet (:mod:`rtl.export`), the
FPGA report's resource count (:mod:`fpga.flow`) and the renormalizing datapath's constant
(:mod:`models.families.rsqrt.datapath`).

A stage rule broken leaves the RTL bit-exact (it only lengthens a path), so only the tests of
the timing contract on the plan itself (``tests/rtl/test_closed_stages.py``) see it.
"""

from .._mutant import planted

__all__ = ["MUTANTS", "KINDS"]

#: What this room's mutants plant, one word each for the table.
KINDS = ("pipeline stage", "operand split", "sheet field", "resource count", "constant")

_PLAN, _UNIT = "rtl/_dataflow.py", "rtl/tangent_unit.py"
_STAGES = "tests/rtl/test_closed_stages.py"
_CLOSED_EXACT = "tests/rtl/test_tangent_unit.py::test_timing_closed_is_bit_exact_under_stalls"

MUTANTS = (
    planted("closed-stage-after-sum", _PLAN,
            'return (last.op in ("add", "scale", "normalize")',
            'return (last.op in ("scale", "normalize")',
            "pipeline stage", "a sum's rounding and saturation share its carry chain's cycle",
            tests=(_STAGES,)),
    planted("closed-stage-round-then-saturate", _PLAN,
            'and last.params["rounding"] == "nearest")',
            'and last.params["rounding"] == "truncate")',
            "pipeline stage", "a rounding adder and the saturation after it in one cycle",
            tests=(_STAGES,)),
    planted("closed-stage-flags-multiplexer", _PLAN,
            'or (node.step == out_step and node.op == "saturate" and any(',
            'or (node.step == "" and node.op == "saturate" and any(',
            "pipeline stage", "the pole policy's multiplexer and the outputs' saturation in "
            "one cycle", tests=(_STAGES,)),
    planted("closed-two-cycle-sum", _PLAN,
            'if node.op == "normalize" or (node.op == "add" and len(node.inputs) > 2):',
            'if node.op == "normalize" or (node.op == "add" and len(node.inputs) > 3):',
            "pipeline stage", "a sum of three terms in one cycle (two carry chains)",
            tests=(_STAGES,)),
    planted("closed-split-product-delay", _PLAN,
            'delay = mul_delay + (slot.multiplier in wide) if node.op == "mul" else 1',
            'delay = mul_delay if node.op == "mul" else 1',
            "operand split", "a split product read before the sum of its halves",
            tests=(_STAGES, _CLOSED_EXACT)),
    planted("closed-split-sign-bit", _PLAN,
            "return low, bool(signed_product and not is_signed and width >= DSP_WIDTH)",
            "return low, bool(signed_product and not is_signed and width > DSP_WIDTH)",
            "operand split", "a 16-bit unsigned operand of a signed product read as signed",
            tests=(_STAGES, _CLOSED_EXACT)),
    planted("closed-split-low-bits", _PLAN,
            "low = max(0, width - DSP_WIDTH)",
            "low = max(0, width - DSP_WIDTH - 1)",
            "operand split", "the fabric's share of a wide operand one bit short",
            tests=(_STAGES, _CLOSED_EXACT)),
    planted("closed-split-fix-weight", _UNIT,
            "([(width - 1, width)] if fix else [])",
            "([(width - 1, width - 1)] if fix else [])",
            "operand split", "the sign bit's lost weight handed to the fabric at half its "
            "value", tests=(_CLOSED_EXACT,)),
    planted("sheet-latency-from-plan", "rtl/export.py",
            '"latency": top.unit.latency,',
            '"latency": top.unit.plan.latency,',
            "sheet field", "the sheet's latency is the plan's, without the timing-closed "
            "output buffer's cycle",
            tests=("tests/rtl/test_tangent_unit.py::test_the_sheet_gives_the_measured_latency",)),
    planted("fpga-carry-luts-dropped", "fpga/flow.py",
            '"lut": counts["lut"] + target.carry_luts * counts["carry"]}',
            '"lut": counts["lut"]}',
            "resource count", "the unit's LUTs counted without the LUT positions its carries "
            "take", tests=("tests/fpga/test_reports.py",)),
    planted("rsqrt-offset-one-low", "models/families/rsqrt/datapath.py",
            'g.add("d.sum", [(-1, "h"), (-1, "ny*ny")], offset=1 << f2, frac=f2 + 1)',
            'g.add("d.sum", [(-1, "h"), (-1, "ny*ny")], offset=(1 << f2) - 1, frac=f2 + 1)',
            "constant", "the renormalizing datapath's 1 - |N|^2 one LSB low",
            tests=("tests/models/test_rsqrt.py",)),
)
