import importlib

import numpy as np
import pytest

from tangent_unit.models.reference import closed_form, implicit_frame, random_unit_pairs
from tangent_unit.scenes.convert import convert_normal_map, to_unit_frame, unit_frame
from tangent_unit.scenes.mesh import decode_normal_map
from tangent_unit.scenes.render import image_error, render
from tangent_unit.scenes.scene import load_scene
from tests.tolerances import FLOAT_IDENTITY


def test_unit_frame_is_the_implicit_frame_and_its_axis_limit_at_the_pole():
    _, n = random_unit_pairs(1000, seed=3)
    t, b = unit_frame(n)
    t0, b0 = implicit_frame(n)
    assert np.allclose(t, t0, atol=FLOAT_IDENTITY) and np.allclose(b, b0, atol=FLOAT_IDENTITY)
    a, _ = random_unit_pairs(1000, seed=4)
    assert np.allclose(to_unit_frame(a, n), closed_form(a, n), atol=1e-11)
    t, b = unit_frame(np.array([[0.0, 1.0, 0.0], [0.0, -1.0, 0.0]]))
    assert np.array_equal(t, [[1, 0, 0], [1, 0, 0]])
    assert np.array_equal(b, [[0, 0, -1], [0, 0, 1]])    # N x T: what `axis` outputs


def test_on_the_floor_the_mikktspace_frame_is_the_axis_frame():
    # u along +x, up the image along -z: T = (1, 0, 0), B = N x T = (0, 0, -1), exactly the
    # unit's frame at the pole with azimuth 0, so the conversion changes no texel.
    scene = load_scene("floor")
    converted = convert_normal_map(scene.mesh)
    assert converted.covered.all()
    diff = np.abs(converted.texels.astype(int) - scene.mesh.normal_map)
    assert diff.max() <= 1


def test_on_the_sphere_the_mikktspace_frame_is_the_units():
    # Latitude-longitude UVs follow the polar angles: dP/du is (Nz, 0, -Nx) R and up the
    # image is north, so the conversion changes no texel beyond re-encoding.
    scene = load_scene("sphere")
    diff = np.abs(convert_normal_map(scene.mesh).texels.astype(int) - scene.mesh.normal_map)
    assert diff.max() <= 1


def test_on_the_torus_the_conversion_mirrors_each_half():
    # The torus's v runs up the outside (phi from the outer equator), so up the image is
    # down the outside: w = -1, B = -(N x T). Outside the unit's frame has T = dP/du and
    # B = N x T, so y changes sign; inside (the normal's horizontal part points at the y
    # axis) its T is -dP/du and its B the map's B, so x changes sign. z (N . n) stays.
    scene = load_scene("torus")
    assert (scene.mesh.tangents[:, 3] == -1).all()
    orig = decode_normal_map(scene.mesh.normal_map)
    conv = decode_normal_map(convert_normal_map(scene.mesh).texels)
    v = (np.arange(orig.shape[0]) + 0.5) / orig.shape[0]
    inner = np.abs(v - 0.5) < 0.2           # v = 0.5: phi = pi, the innermost ring
    outer = np.abs(v - 0.5) > 0.3
    close = 2.5 / 255
    assert np.abs(orig[..., 2] - conv[..., 2]).max() <= close
    assert np.abs(orig[inner, :, 0] + conv[inner, :, 0]).max() <= close
    assert np.abs(orig[inner, :, 1] - conv[inner, :, 1]).max() <= close
    assert np.abs(orig[outer, :, 0] - conv[outer, :, 0]).max() <= close
    assert np.abs(orig[outer, :, 1] + conv[outer, :, 1]).max() <= close


@pytest.mark.parametrize("name", ["sphere", "floor", "torus"])
def test_converted_map_lights_as_the_original_does(name):
    frame = render(load_scene(name), [], size=128)
    psnr, _ = image_error(frame.values["formula"], frame.values["classic"])
    assert psnr > 45


def test_without_the_conversion_the_pictures_part(monkeypatch):
    # The fault the conversion exists for: the asset's map used as if in the unit's frame.
    render_module = importlib.import_module("tangent_unit.scenes.render")
    scene = load_scene("torus")
    monkeypatch.setattr(render_module, "convert_normal_map",
                        lambda mesh, axis: type("Map", (), {"texels": mesh.normal_map})())
    frame = render(scene, [], size=128)
    _, worst = image_error(frame.values["formula"], frame.values["classic"])
    assert worst > 20


def test_chunks_of_texels_do_not_change_the_map(monkeypatch):
    import tangent_unit.scenes.convert as convert
    mesh = load_scene("sphere").mesh
    whole = convert.convert_normal_map(mesh)
    monkeypatch.setattr(convert, "CHUNK_TEXELS", 1000)
    parts = convert.convert_normal_map(mesh)
    assert np.array_equal(whole.texels, parts.texels)
    assert np.array_equal(whole.covered, parts.covered)
