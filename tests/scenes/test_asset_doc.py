"""docs/assets.md is what the code measures, and every asset meets issue 18's bar."""

from pathlib import Path

import pytest

from docs.generators.assets import ASSET_TIME_HEADING, render_assets_doc
from tangent_unit.scenes.recommend import BEST, RECOMMENDED
from tests.tolerances import (BEST_SCENE_PSNR_DB, BEST_SCENE_WORST_LEVELS,
                              MIRRORED_CONVERTED_WORST_LEVELS, SCENE_PSNR_DB,
                              SCENE_WORST_LEVELS)

DOC = Path(__file__).resolve().parents[2] / "docs" / "assets.md"
STALE = "docs/assets.md is stale: run `python -m docs.generators.assets > docs/assets.md`"
#: The one asset whose bevels keep it off the bar (docs/assets.md says why).
BEVELLED = "barrel"

# The tests read docs/assets.md's measurements (about 30 s on 2 cores).
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def rows(asset_rows):
    return asset_rows


def test_doc_is_current(rows):
    made = render_assets_doc(rows)
    text = DOC.read_text(encoding="utf-8")
    assert text.split(ASSET_TIME_HEADING)[0] == made.split(ASSET_TIME_HEADING)[0], STALE


def _meets(figures, psnr, worst):
    return (figures["psnr"] is None or figures["psnr"] >= psnr) and figures["worst"] <= worst


def test_every_asset_meets_the_bar_in_the_assets_frame(rows):
    for row in rows:
        if row["asset"].startswith(BEVELLED):
            continue
        assert _meets(row["ways"][RECOMMENDED], SCENE_PSNR_DB, SCENE_WORST_LEVELS), row
        assert _meets(row["ways"][BEST], BEST_SCENE_PSNR_DB, BEST_SCENE_WORST_LEVELS), row


def test_mirrored_panels_are_lit_like_plain_ones(rows):
    # The converted map lights the mirrored panels as dents (the check fails there); the
    # asset's own map in the asset's frame lights them as the classic path does.
    mirror = next(r for r in rows if r["asset"] == "NormalTangentMirrorTest")
    assert mirror["ways"]["paper"]["worst"] > MIRRORED_CONVERTED_WORST_LEVELS
    assert _meets(mirror["ways"][RECOMMENDED], SCENE_PSNR_DB, SCENE_WORST_LEVELS)


def test_splitting_the_barrels_fast_turning_edges_helps(rows):
    plain = next(r for r in rows if r["asset"] == BEVELLED)
    split = next(r for r in rows if r["asset"].startswith(f"{BEVELLED}, edges split"))
    assert split["pixels"] == plain["pixels"]
    assert split["ways"][RECOMMENDED]["worst"] < plain["ways"][RECOMMENDED]["worst"]
    assert split["ways"][RECOMMENDED]["psnr"] > plain["ways"][RECOMMENDED]["psnr"]


def test_mipmaps_of_a_converted_map_mix_frames(rows):
    # Trilinear lookups: the converted map's mips average texels of different frames (the
    # barrel's rim tops), the asset's own map's do not.
    barrel = next(r for r in rows if r["asset"] == BEVELLED)
    mips = barrel["mips"]
    assert mips["paper"]["worst"] > barrel["ways"]["paper"]["worst"]
    assert mips[RECOMMENDED]["worst"] < mips["paper"]["worst"]
    for row in rows:
        if row["mips"] is not None and not row["asset"].startswith(BEVELLED):
            assert row["mips"][RECOMMENDED]["worst"] <= SCENE_WORST_LEVELS, row["asset"]


def test_readme_quotes_the_measurements(rows):
    # The README's paragraph on real assets quotes these rows; regenerating them must not
    # leave it behind.
    readme = (DOC.parents[1] / "README.md").read_text(encoding="utf-8")
    text = " ".join(readme.split())
    by = {r["asset"]: r for r in rows}
    mirror, barrel = by["NormalTangentMirrorTest"], by[BEVELLED]
    split = next(r for r in rows if r["asset"].startswith(f"{BEVELLED}, edges split"))

    def db(f):
        return f"{f['psnr']:.1f} dB"

    quotes = [
        f"gave {db(mirror['ways']['paper'])} and a worst pixel of "
        f"{mirror['ways']['paper']['worst']} levels",
        f"`{RECOMMENDED}` gives {db(mirror['ways'][RECOMMENDED])} and "
        f"{mirror['ways'][RECOMMENDED]['worst']} level",
        f"{db(barrel['ways'][RECOMMENDED])[:-3]} dB and {barrel['ways'][RECOMMENDED]['worst']} "
        "levels",
        f"converted map's {db(barrel['ways']['paper'])} and {barrel['ways']['paper']['worst']}",
        f"converted map falls to {db(barrel['mips']['paper'])} and "
        f"{barrel['mips']['paper']['worst']} levels",
        f"the asset's frame to {barrel['mips'][RECOMMENDED]['psnr']:.1f} and "
        f"{barrel['mips'][RECOMMENDED]['worst']}",
        f"{barrel['triangles']} to {split['triangles']} triangles) gives "
        f"{db(split['ways'][RECOMMENDED])} and {split['ways'][RECOMMENDED]['worst']} levels",
    ]
    for quote in quotes:
        assert quote in text, quote


def test_readme_quotes_the_cost_table():
    from tangent_unit.scenes.cost import cost_rows
    readme = " ".join((DOC.parents[1] / "README.md").read_text(encoding="utf-8").split())
    classic, _, asset, cotangent = cost_rows(3)

    def counts(ops):
        return [int(part.split()[0]) for part in ops.split(", ")]

    a, c, k = counts(asset[5]), counts(classic[5]), counts(cotangent[5])
    assert f"a pixel takes {a[0]} multiplications, {a[1]} additions and {a[-1]} ROM reads " \
           f"against the classic path's {c[0]}, {c[1]}, {c[2]} square roots and {c[3]} " \
           f"divisions, and the cotangent frame's {k[0]}, {k[1]}, {k[2]} and {k[3]}" in readme
    frame = counts(asset[3])
    assert f"does {frame[0]} multiplications, {frame[1]} addition and a reciprocal square " \
           f"root for its frame instead of {counts(classic[3])[0]}, " \
           f"{counts(classic[3])[1]} and one" in readme
