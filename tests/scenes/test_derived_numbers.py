"""Numbers that docs/scenes.md prints, each checked here against an independent computation on
a small input (the doc's staleness test would pass a bug along to whoever regenerates it):
the worst level of an image comparison, the view direction, the unlit pixels and the
skip speed-up."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.scenes import skip as skip_module
from tangent_unit.scenes.render import image_error
from tangent_unit.scenes.scene import load_scene
from tangent_unit.scenes.streams import PixelStreams, pixel_streams


def test_the_worst_level_is_the_largest_difference_either_way():
    """The bug it exists for: the worst pixel taken as the largest signed difference, so a
    picture darker than the reference reads as no worse than its brightest excess."""
    # Values exactly on levels: 10, 100, 200 against 23, 98, 200: differences -13, +2, 0.
    got = np.array([10.0, 100.0, 200.0]) / 255.0
    ref = np.array([23.0, 98.0, 200.0]) / 255.0
    psnr, worst = image_error(got, ref)
    assert worst == 13
    assert psnr == pytest.approx(10.0 * math.log10(255.0 ** 2 / ((169 + 4) / 3)), abs=1e-12)
    assert image_error(ref, got) == (psnr, 13)
    # Rounded to levels first: 0.4 and 0.6 levels apart round to the same and the next level.
    assert image_error(np.array([100.4 / 255]), np.array([100.0 / 255])) == (None, 0)
    assert image_error(np.array([100.6 / 255]), np.array([100.0 / 255]))[1] == 1
    assert image_error(np.zeros(0), np.zeros(0)) == (None, 0)


def test_the_view_vector_points_back_along_the_pixels_camera_ray():
    """The bug it exists for: V taken from the camera to the surface instead of towards the
    camera (the specular highlight then lights the far side). Checked against the camera's
    own ray through each pixel centre, made here from the camera's eye, target and field of
    view alone, not from the interpolated positions."""
    scene = load_scene("floor")
    size = 16
    s = pixel_streams(scene, size, size)
    cam = scene.camera
    eye, target = np.array(cam.eye), np.array(cam.target)
    forward = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(forward, cam.up)
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    row, col = np.divmod(s.pixels, size)
    half = math.tan(math.radians(cam.fov) / 2)
    x = ((col + 0.5) / size * 2 - 1) * half             # a square picture: aspect 1
    y = (1 - (row + 0.5) / size * 2) * half
    ray = forward + x[:, None] * right + y[:, None] * up
    ray /= np.linalg.norm(ray, axis=1, keepdims=True)
    assert len(s.pixels) > 50
    assert np.allclose(s.view, -ray, atol=1e-9)
    # The floor (y = 0, normals +y) is seen from above: V leaves it upwards.
    assert (s.view[:, 1] > 0).all()


_PAPER = preset("paper")


def _streams():
    """Four pixels of a 4 x 2 picture, N = +z everywhere, two lights: pixel 0 has both lights
    behind its surface, pixel 1 the first, pixel 2 the second, pixel 3 neither."""
    behind, front = [0.0, 0.6, -0.8], [0.6, 0.0, 0.8]
    lights = np.array([[behind, behind, front, front],
                       [behind, front, behind, front]])
    k = 4
    zeros = np.zeros((k, 3))
    return PixelStreams(width=4, height=2, pixels=np.array([0, 2, 5, 7]),
                        triangle=np.zeros(k, dtype=np.int64), weight=np.full((k, 3), 1 / 3),
                        position=zeros, normal=np.tile([0.0, 0.0, 1.0], (k, 1)),
                        uv=np.zeros((k, 2)), tangent=np.tile([1.0, 0.0, 0.0], (k, 1)),
                        bitangent=np.tile([0.0, 1.0, 0.0], (k, 1)), lights=lights,
                        view=np.tile([0.0, 0.0, 1.0], (k, 1)))


def _figures(monkeypatch, runs):
    """skip_figures on :func:`_streams`, the RTL runs replaced by ``runs`` (culled, plain):
    each (cycles per vector, vectors skipped)."""
    calls = []

    def run(streams, short, cull, simulator):
        calls.append(int(np.sum(cull)))
        cycles, skipped = runs[0] if np.any(cull) else runs[1]
        return cycles, skipped, True
    monkeypatch.setattr(skip_module, "_run", run)
    values = np.linspace(0.1, 0.4, 4)
    frame = SimpleNamespace(streams=_streams(),
                            values={"paper": values, "paper-skip": values.copy()})
    figures = skip_module.skip_figures(frame, _PAPER)
    assert calls == [8, 0]                       # the lights culled, then nothing culled
    return figures


def test_unlit_pixels_are_those_that_no_light_reaches(monkeypatch):
    """The bug it exists for: a pixel counted unlit where any one light is behind it, not
    every light. Here 1 pixel of 4 has every light behind it (2 more have one): 25%; 4 of the
    12 vectors (8 lights' and 4 views') take the short path."""
    f = _figures(monkeypatch, [(3.0, 4), (4.0, 0)])
    assert f["unlit_pixels"] == 0.25
    assert f["frame_fraction"] == round(4 / 12, 4)
    assert f["background"] == 0.5                # 4 of the 8 pixels covered
    assert f["image_unchanged"] and f["worst_levels_vs_without"] == 0


def test_the_skip_speed_up_is_the_cycles_without_over_the_cycles_with(monkeypatch):
    """The bug it exists for: the speed-up printed upside down (cycles with over without, a
    slow-down below 1). 4 cycles a vector without skip and 3 with it: 4/3 times as fast."""
    f = _figures(monkeypatch, [(3.0, 4), (4.0, 0)])
    assert f["available"] and f["bit_exact"]
    assert f["cycles_per_vector"] == 3.0 and f["cycles_per_vector_without_skip"] == 4.0
    assert f["speedup"] == 1.3333
    assert f["vectors"] == 12 and f["pixels"] == 4 and f["fraction"] == round(4 / 12, 4)
    # No gain: a speed-up of exactly 1.
    assert _figures(monkeypatch, [(4.0, 0), (4.0, 0)])["speedup"] == 1.0
