import math

import pytest
from hypothesis import assume, given, settings, strategies as st

from tangent_unit.models.adversary import errors_of, measure_bands
from tangent_unit.models.budget import (BANDS, FRAME_TERM, TIGHTNESS, bound_terms, budget_table,
                                        error_bound, rounding_error)
from tangent_unit.models.families.formula9.budget import TERMS
from tangent_unit.models.config import Config, PRESETS, preset
from tangent_unit.models.flags import Flag
from tangent_unit.models.reference import random_unit_pairs
from tests.tolerances import FLOAT_RELATIVE

#: Configurations beside the presets that exercise other roundings, formats and indexes.
EXTRA = [
    Config(name="nearest-index", index_rounding="nearest", out_rounding="nearest"),
    Config(name="wide", in_format="s1.17", dot_format="s1.17", num_format="s1.17",
           out_format="s1.15", rom_entries=4096, rom_format="u6.13"),
    Config(name="seg-small", rom_index="segmented", rom_entries=64, rom_format="u7.9",
           rom_value="minimax", pole_policy="axis"),
    Config(name="narrow-mid", dot_format="s1.10", num_format="s1.12", out_format="s1.12",
           rom_entries=256),
]
#: Formula (9)'s presets (the renormalizing datapath has a bound of its own, with other
#: terms: tests/models/test_rsqrt.py).
CONFIGS = [c for c in PRESETS.values() if c.r_from != "rsqrt"] + EXTRA
IDS = [c.name for c in CONFIGS]


@pytest.mark.parametrize("c", CONFIGS, ids=IDS)
def test_bound_holds_on_adversarial_and_random_vectors(c):
    rows, pole = budget_table(c, random=100_000, per_point=16, search=4, seed=7)
    for row in rows:
        assert row["measured_cells"] <= row["bound"], row
        assert row["measured_random"] <= row["bound"], row
        assert row["vectors_cells"] > 0 and row["vectors_random"] > 0


@pytest.mark.parametrize("name", ["paper", "accurate"])
def test_bound_is_tight_in_every_band(name):
    rows, _ = budget_table(preset(name), random=100_000)
    for row in rows:
        assert row["ratio"] >= TIGHTNESS, row
        assert row["measured"] <= row["bound"], row
        assert row["measured_ulps"] == pytest.approx(row["measured"] / 2.0 ** -14)


@pytest.mark.parametrize("c", CONFIGS, ids=IDS)
def test_terms_are_non_negative_and_add_up_to_the_bound(c):
    for ny_max in BANDS:
        b = bound_terms(c, ny_max)
        assert set(b.terms) == set(TERMS) | ({FRAME_TERM} if c.frame == "asset" else set())
        assert all(v >= 0 for v in b.terms.values())
        assert math.isclose(sum(b.terms.values()), b.bound, rel_tol=FLOAT_RELATIVE)
        for name in ("input_a", "input_n", "round_out"):
            assert b.terms[name] > 0, (name, b)
        # input_ny is 0 where the band's edge cuts the binding cell, rom_index where the
        # cell is a single code; R(Ny) never matches the stored value exactly.
        assert b.terms["rom_index"] + b.terms["input_ny"] > 0, b
        assert b.component in ("x", "y", "z")
        assert b.bound == error_bound(c, ny_max)


def test_terms_follow_from_the_formats():
    paper = bound_terms(preset("paper"), 0.9)
    # out = q(Xn*R): 14 + 11 fraction bits down to 14, truncated: 2**11 - 1 source ulps.
    assert paper.terms["round_out"] == (2 ** 11 - 1) * 2.0 ** -25
    nearest = bound_terms(preset("paper").replace(name="n", out_rounding="nearest"), 0.9)
    assert nearest.terms["round_out"] == 2.0 ** -15
    assert nearest.bound < paper.bound
    # Wider intermediates shrink the internal rounding terms.
    wide = bound_terms(preset("paper").replace(name="w", num_format="s1.16"), 0.9)
    assert wide.terms["round_yn"] < paper.terms["round_yn"]


def test_rounding_error():
    assert rounding_error(28, 14, "truncate") == (2 ** 14 - 1) * 2.0 ** -28
    assert rounding_error(28, 14, "nearest") == 2.0 ** -15
    assert rounding_error(28, 0, "truncate") == 0.0
    assert rounding_error(28, -2, "nearest") == 0.0


@pytest.mark.parametrize("name", ["paper", "accurate"])
def test_bound_grows_with_the_band(name):
    bounds = [error_bound(preset(name), b) for b in (0.0, 0.3, 0.5, 0.9, 0.99, 0.999)]
    assert bounds == sorted(bounds)


def test_rom_term_of_paper_is_the_table_step():
    # Truncated index, entries at k/1024: near 0.9 the ROM's relative error is about
    # Ny R^2 / 1024 (R grows over one cell by that much).
    b = bound_terms(preset("paper"), 0.9)
    ny = 0.9
    step = ny / (1 - ny * ny) / 1024
    assert 0.9 * step < b.terms["rom_index"] < step


def test_pole_vectors_are_outside_every_band():
    c = preset("paper")
    a, n = random_unit_pairs(8, seed=1)
    n[0] = (0.0, 1.0, 0.0)
    n[1] = (0.0, -1.0, 0.0)
    error, flags = errors_of(a, n, c)
    assert (flags[:2] & int(Flag.POLE)).all()
    measured = measure_bands(error, flags, n[:, 1], (0.5, 0.999))
    assert measured.pole == 2
    assert measured.count[1] == 6


@pytest.mark.parametrize("call, message", [
    (lambda: error_bound(preset("paper"), 1.0),
     r"^`ny_max` must be a number in \[0, 1\), not 1\.0$"),
    (lambda: error_bound(preset("paper"), "0.9"),
     r"^`ny_max` must be a number in \[0, 1\), not '0\.9'$"),
    (lambda: budget_table(preset("paper"), ()),
     r"^`bands` must name at least one band, not \(\)$"),
    (lambda: budget_table(preset("paper"), random=-1),
     r"^`random` must be a non-negative integer, not -1$"),
    (lambda: error_bound(Config(name="narrow-out", out_format="s0.10"), 0.5),
     r"^`out_format` s0\.10 of configuration 'narrow-out' cannot hold 1\.0\d+; the error "
     r"bound assumes nothing saturates$"),
])
def test_errors(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def _config(fin, dot, num, out, roundings, index, entries, value):
    for rom_format in ("u5.11", "u7.10", "u9.8"):
        try:
            return Config(name="drawn", in_format=f"s1.{fin}", dot_format=f"s1.{fin + dot}",
                          num_format=f"s1.{fin + num}", out_format=f"s1.{fin + out}",
                          dot_rounding=roundings[0], num_rounding=roundings[1],
                          out_rounding=roundings[2], index_rounding=roundings[3],
                          rom_index=index, rom_entries=entries, rom_format=rom_format,
                          rom_value=value)
        except ValueError:
            continue
    return None


_ROUND = st.sampled_from(["truncate", "nearest"])


@settings(max_examples=12, deadline=None)
@given(fin=st.sampled_from([8, 10, 12, 14, 16]), dot=st.integers(-2, 4), num=st.integers(-2, 2),
       out=st.integers(-4, 1), roundings=st.tuples(_ROUND, _ROUND, _ROUND, _ROUND),
       index=st.sampled_from(["uniform", "segmented"]),
       entries=st.sampled_from([64, 256, 1024, 4096]), value=st.sampled_from(["grid", "minimax"]),
       seed=st.integers(0, 2 ** 16))
def test_bound_holds_for_drawn_configurations(fin, dot, num, out, roundings, index, entries,
                                              value, seed):
    c = _config(fin, dot, num, out, roundings, index, entries, value)
    assume(c is not None)
    rows, _ = budget_table(c, (0.3, 0.9, 0.999), random=20_000, per_point=8, search=2, seed=seed)
    for row in rows:
        assert row["measured"] <= row["bound"], (c, row)
