import copy
import re
import warnings

import numpy as np
import pytest

from models.errors import UserError
from scenes.gltf import SceneWarning, load_glb
from scenes.scene import BARREL, load_scene
from tests.tolerances import MIKKTSPACE_DEGREES


def test_barrel_loads_with_its_attributes_and_map():
    mesh = load_glb(BARREL)
    assert mesh.positions.shape == (856, 3) and mesh.triangles.shape == (1148, 3)
    assert mesh.normal_map.shape == (2048, 2048, 3)
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1)
    assert np.allclose(np.sum(mesh.normals * mesh.tangents[:, :3], axis=1), 0, atol=1e-6)
    ny = np.abs(mesh.normals[:, 1])
    # The node's rotation about y leaves Ny as the file has it.
    assert round(ny.min(), 2) == 0.53 and round(ny.max(), 2) == 0.88


def _edited(barrel_gltf, tmp_path, edit, name="edited.glb"):
    gltf = copy.deepcopy(barrel_gltf)
    edit(gltf)
    path = tmp_path / name
    gltf.save_binary(str(path))
    return str(path)


def _error(path):
    with pytest.raises(UserError) as error:
        load_glb(path)
    return str(error.value)


def test_not_gltf_is_one_line(tmp_path):
    path = tmp_path / "text.glb"
    path.write_text("hello\n")
    assert _error(str(path)) == f"{path}: not a glTF binary file (it does not start with 'glTF')"


def test_truncated_file_is_one_line(tmp_path):
    path = tmp_path / "cut.glb"
    path.write_bytes(BARREL.read_bytes()[:1000])
    message = _error(str(path))
    assert re.fullmatch(rf"{re.escape(str(path))}: not a valid glTF 2\.0 binary file \(.+\)",
                        message)
    assert "\n" not in message


def test_missing_file_is_one_line(tmp_path):
    path = tmp_path / "none.glb"
    assert _error(str(path)) == (f"cannot read scene file {str(path)!r}: No such file or "
                                 f"directory")


def test_lacking_normals_is_named(barrel_gltf, tmp_path):
    def edit(g):
        g.meshes[0].primitives[0].attributes.NORMAL = None
    path = _edited(barrel_gltf, tmp_path, edit)
    assert _error(path) == (f"{path}: mesh 'Cylinder.015' primitive 0 has no NORMAL attribute "
                            f"(vertex normals are needed)")


def test_lacking_uvs_is_named(barrel_gltf, tmp_path):
    def edit(g):
        g.meshes[0].primitives[0].attributes.TEXCOORD_0 = None
    path = _edited(barrel_gltf, tmp_path, edit)
    assert _error(path) == (f"{path}: mesh 'Cylinder.015' primitive 0 has no TEXCOORD_0 "
                            f"attribute (the normal map needs UVs)")


def test_missing_texture_image_is_named(barrel_gltf, tmp_path):
    def edit(g):
        g.images[0].bufferView = None
        g.images[0].uri = "barrel_normal.png"
    path = _edited(barrel_gltf, tmp_path, edit)
    assert _error(path) == (f"{path}: normal texture: image 0 is not embedded in the file (uri "
                            f"'barrel_normal.png'); only a GLB's own images are read")


def test_missing_texture_is_named(barrel_gltf, tmp_path):
    def edit(g):
        g.materials[0].normalTexture.index = 7
    path = _edited(barrel_gltf, tmp_path, edit)
    assert _error(path) == f"{path}: normal texture: texture 7 does not exist"


def test_no_normal_map_is_named(barrel_gltf, tmp_path):
    def edit(g):
        g.materials[0].normalTexture = None
    path = _edited(barrel_gltf, tmp_path, edit)
    assert _error(path) == (f"{path}: no triangle primitive has a material with a normal texture "
                       f"(normalTexture)")


def test_undecodable_texture_is_named(barrel_gltf, tmp_path):
    def edit(g):
        g.images[0].bufferView = 0      # the positions' bytes, not a PNG
    path = _edited(barrel_gltf, tmp_path, edit)
    assert _error(path).startswith(f"{path}: normal texture: image 0 cannot be decoded (")


def test_without_tangents_warns_and_makes_mikktspace_ones(barrel_gltf, tmp_path):
    def edit(g):
        g.meshes[0].primitives[0].attributes.TANGENT = None
    path = _edited(barrel_gltf, tmp_path, edit)
    with pytest.warns(SceneWarning) as caught:
        mesh = load_glb(path)
    assert [str(w.message) for w in caught] == [
        f"{path}: mesh 'Cylinder.015' primitive 0 has no TANGENT attribute; using MikkTSpace "
        f"tangents"]
    exported = load_glb(BARREL).tangents
    cos = np.sum(mesh.tangents[:, :3] * exported[:, :3], axis=1)
    assert np.degrees(np.arccos(np.clip(cos, -1, 1))).max() < MIKKTSPACE_DEGREES
    assert (mesh.tangents[:, 3] == exported[:, 3]).all()


def test_with_tangents_warns_nothing():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_glb(BARREL)


def test_a_glb_path_is_a_scene_and_an_unknown_name_is_refused(tmp_path):
    assert load_scene(str(BARREL)).name == "barrel"
    with pytest.raises(UserError, match=r"^unknown scene 'bareel'; expected one of barrel, "
                                        r"sphere, floor, torus or a glTF binary file "
                                        r"\(\.glb\); did you mean 'barrel'\?$"):
        load_scene("bareel")
