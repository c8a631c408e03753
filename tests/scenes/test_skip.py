"""Run-time skip on a scene: the picture does not change, the RTL matches the model, and the
cycles per vector are what the short path's rule gives (2 after a skipped vector, else 4)."""

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.scenes import skip as skip_module
from tangent_unit.scenes.render import render
from tangent_unit.scenes.scene import load_scene
from tangent_unit.scenes.skip import skip_figures, skip_partner

pytestmark = pytest.mark.sim

PAPER = preset("paper")


@pytest.fixture(scope="module")
def sphere():
    scene = load_scene("sphere")
    return scene, render(scene, list(skip_partner(PAPER)), size=48)


def test_partner_is_the_same_arithmetic_with_and_without_skip():
    without, short = skip_partner(PAPER)
    assert without is PAPER and short.skip == "facing" and short.name == "paper-skip"
    assert skip_partner(short) == (short.replace(name="paper-skip-without-skip", skip="none"),
                                   short)


def test_skip_figures_on_the_sphere(sphere):
    _, frame = sphere
    skip = skip_figures(frame, PAPER, pixels=150)
    assert skip["available"] and skip["bit_exact"] and skip["image_unchanged"]
    assert skip["vectors"] == 3 * 150
    # Every gap is 2 after a skipped vector and 4 after any other, so the mean follows from
    # how many of the first vectors skipped; lights only, never the view.
    skipped = round(skip["fraction"] * skip["vectors"])
    assert 0 < skipped <= 2 * 150
    gaps = skip["vectors"] - 1
    assert skip["cycles_per_vector"] * gaps == pytest.approx(4 * gaps - 2 * skipped, abs=2.01)
    assert 0 < skip["frame_fraction"] < 2 / 3 and 0 <= skip["unlit_pixels"] < 1
    assert 0 < skip["background"] < 1


def test_a_short_path_for_lit_vectors_would_change_the_picture(sphere, monkeypatch):
    # A planted fault: every culled vector (each light's) loses its x and y, lit or not. The
    # check that the picture is unchanged must fail.
    scene, _ = sphere
    from tangent_unit.scenes import shading
    real = shading.transform_floats

    def every_culled(vectors, config, *, cull=None):
        out, result = real(vectors, config, cull=cull)
        if cull is not None:
            out[np.asarray(cull) == 1, :2] = 0.0
        return out, result
    monkeypatch.setattr(shading, "transform_floats", every_culled)
    frame = render(scene, list(skip_partner(PAPER)), size=48)
    skip = skip_figures(frame, PAPER, pixels=50)
    assert not skip["image_unchanged"] and skip["worst_levels_vs_without"] > 0


def test_a_schedule_that_gains_nothing_is_said(sphere):
    scene, _ = sphere
    config = preset("paper-pipelined")
    frame = render(scene, list(skip_partner(config)), size=32)
    skip = skip_figures(frame, config)
    assert skip["available"] is False and skip["image_unchanged"]
    assert skip["why"] == ("`skip` 'facing' gains nothing on schedule 'pipelined' as drawn: a "
                           "vector decides its short path in cycle 1, and the next may enter no "
                           "sooner than the initiation interval 1 after it")
