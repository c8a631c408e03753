"""Planted bugs of the project's bench room (see :mod:`sim.mutants`): the benchmark's claim
and choice logic where two criteria tie or disagree, the floor beside its error table, and
``tangent-unit fit`` (its choice of ROM, the numbers it prints, its argument bounds). Each
names the test that exists for it (issue 20, item 10)."""

from .._mutant import planted

__all__ = ["MUTANTS", "KINDS"]

#: What this room's mutants plant, one word each for the table.
KINDS = ("choice logic", "tie-breaking", "derived number", "argument bound")

_REPORT, _FIT, _COMMAND = "bench/report.py", "scenes/fit.py", "tangent_unit/commands/fit.py"
_T_CHOICES = "tests/bench/test_choices.py"
_T_FIT = "tests/scenes/test_fit_choice.py"
_T_CLI = "tests/tangent_unit/test_cli_fit.py"

MUTANTS = (
    # -- the benchmark's claim and choice ----------------------------------------------------
    planted("bench-choice-luts-first", "bench/growth.py",
            'key=lambda r: (r["dsp"], r["lut"])',
            'key=lambda r: (r["lut"], r["dsp"])',
            "choice logic", "the right choice counts LUT4s before DSPs",
            tests=(f"{_T_CHOICES}::test_the_right_choice_counts_dsps_before_luts",)),
    planted("bench-claim-dsp-bar-strict", _REPORT,
            'dsp <= DSP_BAR * base["dsp"][t]',
            'dsp < DSP_BAR * base["dsp"][t]',
            "tie-breaking", "a unit at exactly 55% of the baseline's DSPs misses the claim",
            tests=(f"{_T_CHOICES}::test_the_bar_itself_meets_the_claim",)),
    planted("bench-claim-equal-error-worse", _REPORT,
            'entry["error"][b]["worst"] > base["error"][b]["worst"]',
            'entry["error"][b]["worst"] >= base["error"][b]["worst"]',
            "tie-breaking", "a band of equal error counted as larger",
            tests=(f"{_T_CHOICES}::test_the_bar_itself_meets_the_claim",)),
    planted("bench-claim-units-tie-rounded-up", _REPORT,
            '["ii"][t]) - 1e-9)',
            '["ii"][t]))',
            "tie-breaking", "exactly equal throughput rounded up to one unit more",
            tests=(f"{_T_CHOICES}::test_equal_throughput_takes_that_many_units_exactly",)),
    # -- the floor beside the error table ----------------------------------------------------
    planted("bench-floor-formula9-sign", "bench/accuracy.py",
            "(ay - ny * s) * r, s]",
            "(ay + ny * s) * r, s]",
            "derived number", "formula (9) beside the floor: y = (Ay + Ny Axyz) R",
            tests=("tests/bench/test_accuracy.py::"
                   "test_formula9_beside_the_floor_is_formula_9_on_the_rounded_n_as_it_is",)),
    # -- tangent-unit fit: its choice, its numbers, its arguments ----------------------------
    planted("fit-rom-tie-goes-later", _FIT,
            "(best is None or rom_bits(passing) < rom_bits(best)):",
            "(best is None or rom_bits(passing) <= rom_bits(best)):",
            "tie-breaking", "of two ROMs of equal bits the later tried wins",
            tests=(f"{_T_FIT}::test_equal_bits_keep_the_first_found",)),
    planted("fit-batch-last-first", _FIT,
            "for passing, _ in found:",
            "for passing, _ in found[::-1]:",
            "tie-breaking", "a batch of pairs searched at once taken last first: of two ROMs "
                            "of equal bits in one batch the later wins",
            tests=(f"{_T_FIT}::test_equal_bits_in_one_batch_keep_the_first_found",)),
    planted("fit-rom-cost-bound-too-high", _FIT,
            "floor_bits = entries * (top.rom_format.int_bits + low)",
            "floor_bits = entries * (top.rom_format.int_bits + high)",
            "choice logic", "a cheaper later ROM dropped by a bound on its cost at the most "
                            "fraction bits",
            tests=(f"{_T_FIT}::test_the_fewest_bits_win",)),
    planted("fit-rom-cells-every-pixel", _FIT,
            "return len(np.unique(inside)),",
            "return len(inside),",
            "derived number", "the ROM cells a fit uses counted per pixel, not per cell",
            tests=(f"{_T_FIT}::"
                   f"test_the_rom_cells_a_fit_uses_are_the_distinct_cells_its_pixels_read",)),
    planted("fit-saving-sign", _COMMAND,
            'saving = 1 - summary["rom_bits"] / summary["paper_rom_bits"]',
            'saving = summary["rom_bits"] / summary["paper_rom_bits"] - 1',
            "derived number", "the printed saving against paper's ROM the wrong way round",
            tests=(f"{_T_CLI}::test_the_printed_saving_has_its_sign",)),
    planted("fit-size-upper-bound", _COMMAND,
            "if not 16 <= args.size <= MAX_SIZE:",
            "if not 16 <= args.size < MAX_SIZE:",
            "argument bound", "fit --size 2048 refused",
            tests=(f"{_T_CLI}::test_the_size_bounds_are_taken",)),
    planted("fit-budget-zero-taken", _COMMAND,
            "if not value > 0 or math.isinf(value):",
            "if not value >= 0 or math.isinf(value):",
            "argument bound", "fit --budget 0 taken",
            tests=(f"{_T_CLI}::test_a_budget_of_zero_or_infinite_is_refused",)),
)
