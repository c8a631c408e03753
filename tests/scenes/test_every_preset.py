"""Every preset renders a scene, its RTL tile bit-exact with its model (a preset added to
models.config.PRESETS is tested here)."""

import pytest

from tangent_unit.models.config import PRESETS
from tangent_unit.scenes import load_scene
from tangent_unit.scenes.report import scene_summary

pytestmark = pytest.mark.sim        # a tile through the RTL


@pytest.mark.parametrize("name", list(PRESETS))
def test_every_preset_renders_a_scene(name):
    summary, _, _ = scene_summary(load_scene("sphere"), PRESETS[name], size=24, tile=4,
                                  skip_pixels=0)
    assert summary["config"] == name and summary["pixels"] > 0
    assert summary["rtl"]["bit_exact"] and summary["rtl"]["worst_levels_vs_model"] == 0
