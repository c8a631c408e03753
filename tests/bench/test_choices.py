"""The benchmark's claim and choice logic where two criteria tie or disagree, on made-up rows
(docs/bench.md's real rows never land on a tie, so its staleness test cannot see these):
the paper's claim at exactly its bars (bench.report.claim_rows) and the right choice where
fewer DSPs and fewer LUTs point at different rows (bench.growth.right_choice)."""

import pytest

from tangent_unit.bench.growth import right_choice
from tangent_unit.bench.report import DSP_BAR, claim_rows

BANDS = ["0.5", "0.9", "0.99", "0.999", "1"]


def _bands(worst, last=None):
    out = {k: {"worst": worst} for k in BANDS}
    if last is not None:
        out["1"] = {"worst": last}
    return out


def _entry(name, dsp, lut, fmax, ii, error, kind="preset"):
    return {"name": name, "kind": kind, "fits": {"t": True}, "dsp": {"t": dsp},
            "lut": {"t": lut}, "fmax_mhz": {"t": fmax}, "ii": {"t": ii}, "error": error}


def _claims(*entries, baseline=None):
    base = baseline or _entry("classic-closed", 20, 500, 130.0, 1, _bands(1e-4),
                              kind="baseline")
    result = {"targets": ["t"], "bands": BANDS, "configs": [base, *entries]}
    return {r["config"]: r for r in claim_rows(result)}


def test_the_bar_itself_meets_the_claim():
    """A unit at exactly every bar meets the claim: 11 DSPs of the baseline's 20 (0.55), as
    many LUT4s, the same Fmax, the same error in every band. The bug it exists for: a bar
    taken as strict (at the bar counted as missing it)."""
    assert DSP_BAR == 0.55
    rows = _claims(_entry("at-the-bar", 11, 500, 130.0, 1, _bands(1e-4)))
    r = rows["at-the-bar"]
    assert r["units"] == 1 and r["dsp"] == 11 and r["dsp_ratio"] == 0.55
    assert r["worse_bands"] == [] and r["meets"]


@pytest.mark.parametrize("name, dsp, lut, fmax, error, worse", [
    ("one-dsp-over", 12, 500, 130.0, _bands(1e-4), []),
    ("one-lut-over", 11, 501, 130.0, _bands(1e-4), []),
    ("slower", 11, 500, 129.9, _bands(1e-4), []),
    ("coarser-in-one-band", 11, 500, 130.0,
     {**_bands(1e-4), "0.99": {"worst": 1.0001e-4}}, ["0.99"]),
])
def test_one_criterion_past_its_bar_fails_the_claim(name, dsp, lut, fmax, error, worse):
    """The criteria disagree: every one at its bar but one just past it, and that one
    decides."""
    r = _claims(_entry(name, dsp, lut, fmax, 1, error))[name]
    assert r["worse_bands"] == worse and not r["meets"]


def test_the_band_of_every_vector_is_not_judged():
    """|Ny| <= 1 holds the pole, where a unit that sees only N has no frame to match: a larger
    error there alone still meets the claim."""
    r = _claims(_entry("pole", 11, 500, 130.0, 1, _bands(1e-4, last=2.0)))["pole"]
    assert r["worse_bands"] == [] and r["meets"]


def test_equal_throughput_takes_that_many_units_exactly():
    """135.2 MHz at II 4 is 33.8 M vectors/s, a third of the baseline's 101.4 MHz at II 1: 3
    units match it exactly (the floating-point quotient is 3.0000000000000004). The bug it
    exists for: the tie rounded up to a fourth unit."""
    base = _entry("classic-closed", 16, 500, 101.4, 1, _bands(1e-4), kind="baseline")
    assert 101.4 / (135.2 / 4) > 3                      # the premise: the tie is inexact
    r = _claims(_entry("third", 2, 100, 135.2, 4, _bands(1e-4)), baseline=base)["third"]
    assert r["units"] == 3 and r["dsp"] == 6 and r["lut"] == 300
    # A hair slower than a third takes the fourth unit.
    r = _claims(_entry("slower", 2, 100, 135.1, 4, _bands(1e-4)), baseline=base)["slower"]
    assert r["units"] == 4


def _row(name, worst, dsp, lut):
    return {"name": name, "error": {"0.99": {"worst": worst}}, "dsp": dsp, "lut": lut}


def test_the_right_choice_counts_dsps_before_luts():
    """Fewer DSPs and fewer LUT4s disagree: 4 DSPs and 900 LUT4s against 5 and 200; the
    fewest DSPs decide, the LUT4s only between equal DSPs. The bug it exists for: the LUT4s
    compared first."""
    rows = [_row("few-luts", 1e-3, 5, 200), _row("few-dsps", 1e-3, 4, 900),
            _row("few-dsps-fewer-luts", 1e-3, 4, 800), _row("coarse", 1e-2, 1, 10)]
    got = right_choice(rows, "0.99", (1e-3, 1e-2))
    assert [(goal, row["name"]) for goal, row in got] == [
        (1e-3, "few-dsps-fewer-luts"), (1e-2, "coarse")]


def test_a_full_tie_keeps_the_row_listed_first():
    """Equal DSPs and equal LUT4s: the row listed first stays the choice."""
    rows = [_row("first", 1e-3, 4, 800), _row("second", 1e-3, 4, 800)]
    assert right_choice(rows, "0.99", (1e-3,))[0][1]["name"] == "first"
