"""The growth families: their configurations, and the right-choice rule."""

import pytest

from tangent_unit.bench.growth import FAMILIES, WIDTHS, growth_config, hardware_points, right_choice
from tangent_unit.models.config import preset


def test_families_scale_their_preset():
    c = growth_config("cheap", 16, 1024)
    assert c == preset("cheap").replace(name="cheap-w16-r1024", rom_format="u7.9")
    p = growth_config("paper", 16, 1024)
    assert p == preset("paper").replace(name="paper-w16-r1024", rom_format="u5.11")
    a = growth_config("accurate", 12, 256, timing="closed")
    assert (str(a.in_format), str(a.dot_format), str(a.num_format)) == ("s1.10", "s1.12",
                                                                         "s1.12")
    assert a.name == "accurate-w12-r256-closed" and a.timing == "closed"
    # The ROM value is as wide as the inputs, with the integer bits the largest R needs.
    for family in FAMILIES:
        for width in (10, 18):
            config = growth_config(family, width, 256)
            assert config.rom_format.width == width
            with pytest.raises(ValueError, match="cannot hold the largest ROM value"):
                config.replace(rom_format=f"u{config.rom_format.int_bits - 1}."
                                          f"{config.rom_format.frac_bits}")


def test_unknown_family():
    with pytest.raises(ValueError, match=r"^`family` must be one of paper, cheap, accurate, "
                                         r"not 'fast'$"):
        growth_config("fast", 16, 1024)


def test_hardware_points_skip_what_cannot_exist():
    points = hardware_points()
    assert ("paper", 10, 1024) not in points          # 1024 entries, 256 |Ny| codes
    assert ("paper", 12, 1024) in points and ("cheap", 10, 1024) in points
    assert len(points) == 2 * len(WIDTHS) - 1 + 2
    with pytest.raises(ValueError, match=r"must be at most 2\*\*8 for a uniform index"):
        growth_config("paper", 10, 1024)


def _row(name, worst, dsp, lut):
    return {"name": name, "error": {"0.99": {"worst": worst}}, "dsp": dsp, "lut": lut}


def test_right_choice_is_the_cheapest_that_meets_the_goal():
    rows = [_row("a", 1e-2, 2, 100), _row("b", 1e-3, 5, 300), _row("c", 1e-3, 5, 200),
            _row("d", 1e-4, None, None)]
    got = right_choice(rows, "0.99", (2e-2, 1e-3, 1e-4))
    assert [(goal, row and row["name"]) for goal, row in got] == [
        (2e-2, "a"), (1e-3, "c"), (1e-4, None)]
    # At the goal exactly counts as meeting it.
    assert right_choice(rows, "0.99", (1e-2,))[0][1]["name"] == "a"
