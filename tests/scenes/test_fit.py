"""tangent-unit fit's work: the axis from the pixels, the cheapest ROM within the budget,
proved on the picture; the floor is the test of the axis (its normals are the paper's pole)."""

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.scenes.scene import KHRONOS
from tangent_unit.scenes.fit import choose_axis, fit_scene, rom_bits
from tangent_unit.scenes.render import image_error, render
from tangent_unit.scenes.scene import load_scene
from tests.tolerances import CONVERSION_WORST_LEVELS, FIT_ROM_SAVING, SCENE_WORST_LEVELS


@pytest.fixture(scope="module")
def floor_fit():
    return fit_scene(load_scene("floor"), size=256)


@pytest.fixture(scope="module")
def barrel_fits():
    scene = load_scene("barrel")
    return {budget: fit_scene(scene, budget=budget) for budget in (0.5, 1.0, "paper")}


def test_the_axis_is_the_one_the_pixels_keep_farthest_from():
    rng = np.random.default_rng(0)
    n = rng.normal(size=(1000, 3)) * [1.0, 0.1, 1.0]
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    assert choose_axis(n)[0] == "y"
    assert choose_axis(n[:, [1, 0, 2]])[0] == "x"
    assert choose_axis(n[:, [0, 2, 1]])[0] == "z"
    # A tie goes to the paper's y.
    assert choose_axis(np.tile([0.0, 0.0, 1.0], (10, 1)))[0] == "y"


def test_the_floor_is_fitted_off_its_pole_and_its_picture_is_right(floor_fit):
    s = floor_fit.summary
    assert s["axis"] in ("x", "z") and s["axis_quantiles"]["y"] == 1.0
    assert s["unit_levels"] <= 0.5
    assert s["worst_levels"] <= 1 < s["paper"]["worst_levels"]
    # The saved configuration renders the same picture through tangent-unit scene's path.
    config = floor_fit.config
    frame = render(load_scene("floor"), [config], size=256)
    psnr, worst = image_error(frame.values[config.name], frame.values["classic"])
    assert worst <= 1 and round(psnr, 3) == s["psnr_db"]
    assert rom_bits(config) < rom_bits(preset("paper")) / 100


def test_paper_about_the_fitted_axis_lights_the_floor(floor_fit):
    # paper's own datapath and clamp pole policy, about the axis the fit chose: the floor's
    # normals are far from its pole, and the picture is right; about y (the fault the axis
    # exists for) they are all on it.
    scene = load_scene("floor")
    moved = preset("paper").replace(name="moved", axis=floor_fit.config.axis)
    _, worst = image_error(*(render(scene, [moved], size=128).values[k]
                             for k in ("moved", "classic")))
    _, paper = image_error(*(render(scene, [preset("paper")], size=128).values[k]
                             for k in ("paper", "classic")))
    assert worst <= 1 and paper > 10 * CONVERSION_WORST_LEVELS


@pytest.mark.slow       # the barrel's fits (barrel_fits: about 25 s on 2 cores)
@pytest.mark.parametrize("budget", [0.5, 1.0, "paper"])
def test_the_barrel_fit_meets_its_budget(barrel_fits, budget):
    s = barrel_fits[budget].summary
    assert s["axis"] == "y"
    assert s["unit_levels"] <= s["limits"]["worst_levels"]
    if budget == "paper":
        assert s["unit_rms_levels"] <= s["paper_unit_rms_levels"]
        assert s["limits"]["worst_levels"] == s["paper_unit_levels"]
    assert s["rom_bits"] < s["paper_rom_bits"]


@pytest.mark.slow       # the barrel's fits (barrel_fits: about 25 s on 2 cores)
def test_the_barrel_fit_is_the_least_that_meets_it(barrel_fits):
    from tangent_unit.scenes import fit as fit_module
    config = barrel_fits[0.5].config
    fewer = config.replace(rom_format=f"u{config.rom_format.int_bits}."
                                      f"{config.rom_format.frac_bits - 1}")
    scene = load_scene("barrel")
    streams = fit_module.pixel_streams(scene, 512, 512)
    classic = fit_module.blinn_phong(
        fit_module.decode_normal_map(fit_module.sample_bilinear(scene.mesh.normal_map,
                                                                streams.uv)),
        *fit_module.classic_vectors(streams), scene.intensities)
    judge = fit_module._Judge(scene, streams, classic,
                              fit_module.cached_normal_map(scene.mesh).converted.texels)
    judge.set_reference("y")
    assert judge.moves(config)[0] <= 0.5 < judge.moves(fewer)[0]


def test_the_mirror_tests_fit_carries_the_assets_frame():
    # Its UVs are shared by surfaces whose frames disagree: the converted map cannot serve
    # them (paper's picture 242 levels off), so the fit carries the asset's frame and judges
    # its candidates on the picture against the classic one.
    scene = load_scene(str(KHRONOS["NormalTangentMirrorTest"]))
    s = fit_scene(scene, size=128).summary
    assert s["cure"] == "asset frame" and s["axis"] == "per triangle"
    assert s["uvs"]["shared"] > 0.3 and s["uvs"]["disagree"] > 0.3
    assert s["uvs"]["verdict"] == "shared or mirrored UVs: carry the asset's frame"
    assert s["worst_levels"] <= SCENE_WORST_LEVELS < s["paper"]["worst_levels"]
    assert s["rom_bits"] < s["paper_rom_bits"]


def test_a_scene_whose_uvs_are_its_own_keeps_the_converted_map():
    s = fit_scene(load_scene("sphere"), size=64).summary
    assert s["cure"] == "converted map" and s["uvs"]["disagree"] == 0


@pytest.mark.slow       # the barrel's fits (barrel_fits: about 25 s on 2 cores)
def test_a_worst_pixel_budget_of_one_level_saves_the_issues_share(barrel_fits):
    # Issue 10: at least 30% fewer ROM bits than paper; here with every pixel within one
    # level of formula (9), where paper's picture moves by four.
    s = barrel_fits[1.0].summary
    assert s["rom_bits"] <= (1 - FIT_ROM_SAVING) * s["paper_rom_bits"]
    assert s["unit_levels"] < s["paper_unit_levels"]


def test_a_bad_budget_is_refused():
    with pytest.raises(ValueError, match=r"^`budget` must be a positive number of levels or "
                                         r"'paper', not -1$"):
        fit_scene(load_scene("floor"), budget=-1)


def _chosen(result):
    """A fit's choice and its summary, less what measures the search (its time, the
    candidates it ran)."""
    return result.config, {k: v for k, v in result.summary.items()
                           if k not in ("seconds", "candidates")}


def test_the_search_on_workers_chooses_as_one_at_a_time():
    """Two workers search two (depth, index) pairs at once, each on its own copy of the
    picture's judge; the choice, every figure of it, is the one-at-a-time search's (the
    batch's rules on made-up judges: tests/scenes/test_fit_choice.py)."""
    scene = load_scene("sphere")
    one, two = fit_scene(scene, size=64), fit_scene(scene, size=64, workers=2)
    assert _chosen(two) == _chosen(one)
    assert two.summary["candidates"] >= one.summary["candidates"]
