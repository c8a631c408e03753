"""One contract for every scene format in scenes.formats.SCENE_FORMATS: a small file of its
kind loads into a Mesh, by itself and as a scene; add a format and give it a sample here."""

import re

import numpy as np
import pygltflib
import pytest

from tangent_unit.models.errors import UserError
from tangent_unit.scenes.formats import (SCENE_FORMATS, files_text, path_metavar, scene_format,
                                         suffixes_text)
from tangent_unit.scenes.mesh import Mesh
from tangent_unit.scenes.scene import BARREL, load_scene


def _gltf_from_glb(glb, folder):
    """The .glb at ``glb`` as a .gltf in ``folder``, its buffer a data: URI."""
    gltf = pygltflib.GLTF2().load_binary(str(glb))
    gltf.convert_buffers(pygltflib.BufferFormat.DATAURI)
    path = folder / f"{glb.stem}.gltf"
    gltf.save_json(str(path))
    return path


#: A small file of each format: suffix -> (folder -> path).
SAMPLES = {
    ".glb": lambda folder: BARREL,
    ".gltf": lambda folder: _gltf_from_glb(BARREL, folder),
}


def test_every_format_has_a_sample():
    assert list(SAMPLES) == list(SCENE_FORMATS)


@pytest.mark.parametrize("suffix", list(SCENE_FORMATS))
def test_a_file_of_each_format_loads_into_a_mesh(suffix, tmp_path):
    form = SCENE_FORMATS.lookup(suffix)
    assert form.suffix == suffix == suffix.lower() and suffix.startswith(".")
    assert form.family and form.description
    path = SAMPLES[suffix](tmp_path)
    assert str(path).endswith(suffix) and scene_format(path) is form
    mesh = form.load(path)
    assert isinstance(mesh, Mesh)
    n = len(mesh.positions)
    assert n > 0 and mesh.positions.shape == mesh.normals.shape == (n, 3)
    assert mesh.uvs.shape == (n, 2) and mesh.tangents.shape == (n, 4)
    assert len(mesh.triangles) > 0 and mesh.triangles.shape[1] == 3
    assert 0 <= mesh.triangles.min() and mesh.triangles.max() < n
    assert mesh.normal_map.ndim == 3 and mesh.normal_map.shape[2] == 3
    scene = load_scene(str(path))
    assert scene.name == path.stem
    assert np.array_equal(scene.mesh.positions, mesh.positions)


@pytest.mark.parametrize("suffix", list(SCENE_FORMATS))
def test_each_format_is_named_in_the_texts(suffix):
    assert suffix in files_text() and suffix in suffixes_text()
    assert f"PATH{suffix}" in path_metavar().split("|")
    assert scene_format(f"a/b{suffix.upper()}") is SCENE_FORMATS[suffix]


def test_the_texts_name_the_formats_family_by_family():
    assert files_text() == "a glTF file (.glb or .gltf)"
    assert files_text(versions=True) == "a glTF 2.0 file (.glb or .gltf)"
    assert suffixes_text() == ".glb or .gltf"
    assert path_metavar() == "PATH.glb|PATH.gltf"


def test_an_unknown_suffix_is_refused():
    assert scene_format("mesh.obj") is None
    with pytest.raises(UserError, match=r"^unknown scene format '\.obj'; expected one of "
                                        r"\.glb, \.gltf$"):
        SCENE_FORMATS.lookup(".obj")
    message = ("unknown scene 'mesh.obj'; expected one of barrel, sphere, floor, torus or a "
               "glTF file (.glb or .gltf)")
    with pytest.raises(UserError, match=rf"^{re.escape(message)}$"):
        load_scene("mesh.obj")
