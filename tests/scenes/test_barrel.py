"""Issue 10's bar on the barrel: the picture shaded in the unit's frame with the converted
map against the classic picture with the asset's map (the doc's measurements)."""

import pytest

from tangent_unit.models.axes import AXES
from docs.generators.scenes import DOC_PRESETS
from tests.tolerances import BEST_PRESET_PSNR_DB, CONVERSION_PSNR_DB, CONVERSION_WORST_LEVELS

# Every test reads docs/scenes.md's measurements (doc_rows: about 50 s on 2 cores).
pytestmark = pytest.mark.slow


def _barrel(rows):
    return next(r for r in rows if r["scene"] == "barrel")


@pytest.mark.parametrize("way", ["formula", "paper"])
def test_psnr_of_the_converted_map(doc_rows, way):
    psnr, _ = _barrel(doc_rows)["errors"][way]
    assert psnr >= CONVERSION_PSNR_DB


def test_best_preset_psnr(doc_rows):
    errors = _barrel(doc_rows)["errors"]
    assert max(errors[name][0] for name in DOC_PRESETS) >= BEST_PRESET_PSNR_DB


@pytest.mark.xfail(strict=True, reason="the barrel's rim tops carry the normal through the pole "
                   "along a line: the unit's frame turns half a turn across it and a bilinear "
                   "lookup there mixes texels of opposite frames (13 levels, docs/scenes.md)")
@pytest.mark.parametrize("way", ["formula", "paper"])
def test_worst_pixel_of_the_converted_map(doc_rows, way):
    _, worst = _barrel(doc_rows)["errors"][way]
    assert worst <= CONVERSION_WORST_LEVELS


def test_paper_fails_on_the_floor_and_the_axis_policy_does_not(doc_rows):
    # Every floor normal is on the pole: paper's clamp policy outputs x = y = 0 there.
    floor = next(r for r in doc_rows if r["scene"] == "floor")["errors"]
    assert floor["paper"][1] > 50
    assert floor["accurate"][1] <= 2 and floor["nxz"][1] <= 2


def test_the_pole_moved_off_the_line_meets_the_worst_pixel_bar(doc_rows):
    # About x the rim tops' normals no longer cross the pole: the float64 formula and the
    # floor preset keep every pixel within the bar, the best preset above 50 dB.
    axes = _barrel(doc_rows)["axes"]
    best = min(AXES, key=lambda a: axes[a]["formula"][1])
    assert best != "y"
    assert axes["y"]["formula"][1] > CONVERSION_WORST_LEVELS
    psnr, worst = axes[best]["floor"]
    assert axes[best]["formula"][1] <= CONVERSION_WORST_LEVELS
    assert worst <= CONVERSION_WORST_LEVELS and psnr >= BEST_PRESET_PSNR_DB
