import base64
import copy
import io
import json
import math
import os
from pathlib import Path
import re
import struct
import warnings
from urllib.parse import quote

import numpy as np
from PIL import Image
import pytest

from tangent_unit.models.errors import UserError
from tangent_unit.scenes import load_gltf as exported_load_gltf
from tangent_unit.scenes.gltf import SceneWarning, load_glb, load_gltf
from tangent_unit.scenes.mikktspace import mikktspace_tangents
from tangent_unit.scenes.scene import BARREL, load_scene
from tests.tolerances import FLOAT_IDENTITY, MIKKTSPACE_DEGREES

#: Khronos sample assets (glTF-Sample-Assets, CC BY 4.0), shipped with their licences.
KHRONOS_DIR = BARREL.parent / "khronos"


def _khronos(name):
    """A Khronos sample asset's .glb."""
    return str(KHRONOS_DIR / name / f"{name}.glb")


def _refuses(path, message):
    """``load_gltf(path)`` raises exactly ``"{path}: {message}"``."""
    with pytest.raises(UserError, match=rf"^{re.escape(f'{path}: {message}')}$"):
        load_gltf(path)


# A small asset, built here ------------------------------------------------------------------

_COMPONENT_TYPES = {np.dtype(np.int8): 5120, np.dtype(np.uint8): 5121,
                    np.dtype(np.int16): 5122, np.dtype(np.uint16): 5123,
                    np.dtype(np.uint32): 5125, np.dtype(np.float32): 5126}
_TYPES = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}

#: A unit square in the xy plane facing +z, u along +x and v down the image (along -y): its
#: frame is T = +x, B = +y, w = +1.
QUAD_POSITIONS = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
QUAD_UVS = np.array([[0.0, 1], [1, 1], [1, 0], [0, 0]])
QUAD_TRIANGLES = np.array([[0, 1, 2], [0, 2, 3]])
NORMAL_MAP = np.arange(4 * 4 * 3, dtype=np.uint8).reshape(4, 4, 3) * 5


def _png(pixels=NORMAL_MAP, fmt="PNG"):
    data = io.BytesIO()
    Image.fromarray(pixels).save(data, fmt)
    return data.getvalue()


class _Asset:
    """A glTF document under construction, its arrays appended to one buffer: one node,
    one mesh with one primitive, its material's normal texture an embedded PNG."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
                    "nodes": [{"mesh": 0}],
                    "meshes": [{"primitives": [{"attributes": {}, "material": 0}]}],
                    "materials": [{"normalTexture": {"index": 0}}],
                    "textures": [{"source": 0}], "images": [], "accessors": [],
                    "bufferViews": [], "buffers": [{"byteLength": 0}]}
        self.blob = bytearray()

    @property
    def prim(self):
        return self.doc["meshes"][0]["primitives"][0]

    def view(self, data, **fields):
        while len(self.blob) % 4:
            self.blob.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.blob),
                                        "byteLength": len(data), **fields})
        self.blob += data
        self.doc["buffers"][0]["byteLength"] = len(self.blob)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, array, *, normalized=False, **fields):
        array = np.asarray(array)
        width = 1 if array.ndim == 1 else array.shape[1]
        acc = {"bufferView": self.view(array.astype(array.dtype.newbyteorder("<")).tobytes()),
               "componentType": _COMPONENT_TYPES[array.dtype], "count": len(array),
               "type": _TYPES[width], **fields}
        if normalized:
            acc["normalized"] = True
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1


def _quad(*, positions=QUAD_POSITIONS, normals=None, uvs=QUAD_UVS, tangents=True, uv1=None,
          indices=QUAD_TRIANGLES, normalized=()):
    """The quad (float32 unless an array says otherwise); ``normalized`` names the
    attributes stored normalized."""
    asset = _Asset()
    if normals is None:
        normals = np.tile([0.0, 0, 1], (len(positions), 1))
    if tangents is True:
        tangents = np.tile([1.0, 0, 0, 1], (len(positions), 1))
    arrays = {"POSITION": positions, "NORMAL": normals, "TEXCOORD_0": uvs,
              "TANGENT": tangents, "TEXCOORD_1": uv1}
    for name, array in arrays.items():
        if array is not None:
            array = np.asarray(array)
            if array.dtype == np.float64:
                array = array.astype(np.float32)
            asset.prim["attributes"][name] = asset.accessor(
                array, normalized=name in normalized)
    asset.prim["indices"] = asset.accessor(np.asarray(indices, dtype=np.uint16).reshape(-1))
    asset.doc["images"].append({"bufferView": asset.view(_png()), "mimeType": "image/png"})
    return asset


def _glb_bytes(doc, blob):
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    blob = bytes(blob) + b"\0" * (-len(blob) % 4)
    chunks = (struct.pack("<II", len(text), 0x4E4F534A) + text
              + struct.pack("<II", len(blob), 0x004E4942) + blob)
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks


def _glb(tmp_path, asset, name="quad.glb"):
    path = tmp_path / name
    path.write_bytes(_glb_bytes(asset.doc, asset.blob))
    return str(path)


def _gltf(tmp_path, asset, name="quad.gltf", *, bin_name="quad.bin", image_name=None,
          data_uris=False):
    """The asset as a .gltf with its buffer in ``bin_name`` (percent-encoded in the URI) or
    a data: URI, and with ``image_name``, its image in that file (or a data: URI) too."""
    doc = copy.deepcopy(asset.doc)
    folder = tmp_path / "asset"
    folder.mkdir(exist_ok=True)
    if data_uris:
        doc["buffers"][0]["uri"] = ("data:application/octet-stream;base64,"
                                    + base64.b64encode(bytes(asset.blob)).decode())
    else:
        doc["buffers"][0]["uri"] = quote(bin_name)
        (folder / bin_name).write_bytes(bytes(asset.blob))
    if image_name is not None:
        png = _png()
        if data_uris:
            doc["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(png).decode()}]
        else:
            doc["images"] = [{"uri": quote(image_name)}]
            (folder / image_name).write_bytes(png)
    path = folder / name
    path.write_text(json.dumps(doc))
    return str(path)


def _load(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return load_gltf(path)


def test_the_quad_loads_as_built(tmp_path):
    mesh = _load(_glb(tmp_path, _quad()))
    assert mesh.name == "mesh" and mesh.normal_scale == 1.0
    assert np.array_equal(mesh.positions, QUAD_POSITIONS)
    assert np.array_equal(mesh.uvs, QUAD_UVS)
    assert np.array_equal(mesh.tangents, np.tile([1.0, 0, 0, 1], (4, 1)))
    assert np.array_equal(mesh.triangles, QUAD_TRIANGLES)
    assert np.array_equal(mesh.normal_map, NORMAL_MAP)
    assert load_glb is load_gltf and exported_load_gltf is load_gltf


# The built-in barrel and the Khronos assets -------------------------------------------------

def test_barrel_loads_with_its_attributes_and_map():
    mesh = load_glb(BARREL)
    assert mesh.positions.shape == (856, 3) and mesh.triangles.shape == (1148, 3)
    assert mesh.normal_map.shape == (2048, 2048, 3)
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1)
    assert np.allclose(np.sum(mesh.normals * mesh.tangents[:, :3], axis=1), 0, atol=1e-6)
    ny = np.abs(mesh.normals[:, 1])
    # The node's rotation about y leaves Ny as the file has it.
    assert round(ny.min(), 2) == 0.53 and round(ny.max(), 2) == 0.88


def test_khronos_normal_tangent_test_gets_mikktspace_tangents():
    path = _khronos("NormalTangentTest")
    with pytest.warns(SceneWarning) as caught:
        mesh = load_gltf(path)
    assert [str(w.message) for w in caught] == [
        f"{path}: mesh 'NormalTangentTest_low' primitive 0 has no TANGENT attribute; using "
        f"MikkTSpace tangents"]
    assert mesh.positions.shape == (3983, 3) and mesh.triangles.shape == (7774, 3)
    assert np.allclose(np.linalg.norm(mesh.tangents[:, :3], axis=1), 1)
    assert np.allclose(np.sum(mesh.normals * mesh.tangents[:, :3], axis=1), 0, atol=1e-9)


def test_khronos_mirror_test_keeps_both_handednesses():
    mesh = _load(_khronos("NormalTangentMirrorTest"))
    assert mesh.positions.shape == (2770, 3) and mesh.triangles.shape == (5240, 3)
    assert set(np.unique(mesh.tangents[:, 3])) == {-1.0, 1.0}
    assert np.allclose(np.sum(mesh.normals * mesh.tangents[:, :3], axis=1), 0, atol=1e-6)


# The container and the JSON -----------------------------------------------------------------

def test_not_gltf_is_one_line(tmp_path):
    path = tmp_path / "text.glb"
    path.write_text("hello\n")
    _refuses(str(path), "not a glTF binary file (it does not start with 'glTF')")


def test_truncated_file_is_one_line(tmp_path):
    path = tmp_path / "cut.glb"
    path.write_bytes(BARREL.read_bytes()[:1000])
    _refuses(str(path), "not a valid glTF 2.0 binary file (its header says 3761152 bytes, "
                        "the file has 1000)")


def test_missing_file_is_one_line(tmp_path):
    path = tmp_path / "none.glb"
    with pytest.raises(UserError, match=rf"^cannot read scene file "
                                        rf"{re.escape(repr(str(path)))}: No such file or "
                                        rf"directory$"):
        load_gltf(str(path))


_JSON, _BIN = 0x4E4F534A, 0x004E4942
_VERSION_2 = b'{"asset": {"version": "2.0"}}   '


def _container(chunks):
    return b"glTF" + struct.pack("<II", 2, 12 + len(chunks)) + chunks


def _chunk(kind, data):
    return struct.pack("<II", len(data), kind) + data


@pytest.mark.parametrize("data, message", [
    (_container(struct.pack("<II", 4, 0x004E4942) + bytes(4)), "its first chunk is not JSON"),
    (_container(struct.pack("<II", 1 << 20, 0x4E4F534A) + b"{}  "),
     "chunk 0 (1048576 bytes) runs past the end of the file"),
    (_container(struct.pack("<II", 4, 0x4E4F534A) + b"{}  " + b"BIN"),
     "chunk 1's header is cut short"),
    (_container(b""), "its first chunk is not JSON"),
    (_glb_bytes({"asset": {"version": "2.0"}}, b"") + b"\0\0",
     f"its header says {len(_glb_bytes({'asset': {'version': '2.0'}}, b''))} bytes, the file "
     f"has {len(_glb_bytes({'asset': {'version': '2.0'}}, b'')) + 2}"),
    (_container(struct.pack("<II", 4, 0x4E4F534A) + b"\xff\xfe{}"),
     "its JSON is not UTF-8: 'utf-8' codec can't decode byte 0xff in position 0: invalid "
     "start byte"),
    # pygltflib would take the last of several BIN or JSON chunks.
    (_container(_chunk(_JSON, _VERSION_2) + _chunk(0x5458455A, bytes(4)) + _chunk(_BIN, b"")),
     "chunk 2 is a BIN chunk; only chunk 0 may be JSON and chunk 1 BIN"),
    (_container(_chunk(_JSON, _VERSION_2) + _chunk(_BIN, b"") + _chunk(_JSON, b"{}  ")),
     "chunk 2 is a JSON chunk; only chunk 0 may be JSON and chunk 1 BIN"),
], ids=["bin first", "json past the end", "cut chunk header", "no chunk", "trailing bytes",
        "not utf-8", "bin third", "second json"])
def test_broken_glb_container_is_one_line(tmp_path, data, message):
    path = tmp_path / "broken.glb"
    path.write_bytes(data)
    _refuses(str(path), f"not a valid glTF 2.0 binary file ({message})")


@pytest.mark.parametrize("text, message", [
    ("", "not a valid glTF 2.0 file (its JSON is invalid: Expecting value: line 1 column 1 "
         "(char 0))"),
    ("[1]", "not a valid glTF 2.0 file (its JSON is list, not an object)"),
    ("[" * 100000, "not a valid glTF 2.0 file (its JSON is nested too deeply)"),
    ('{"nodes": []}', "not a valid glTF 2.0 file (it has no asset.version)"),
    ('{"asset": {"version": "1.0"}}', "glTF version must be 2.x, not '1.0'"),
    ('{"asset": {"version": "2.0"}, "nodes": 5}', "nodes must be a JSON array, not 5"),
])
def test_bad_json_is_one_line(tmp_path, text, message):
    path = tmp_path / "bad.gltf"
    path.write_text(text)
    _refuses(str(path), message)


#: (edit of the quad's document, the message): values that pygltflib would coerce (1.5 to 1,
#: "yes" to True, 5 to "5") or fail on, refused by the check of the raw JSON before it.
RAW_TYPES = {
    "a boolean as a string": (lambda d: d["accessors"][0].update(normalized="yes"),
                              "accessor 0's normalized must be true or false, not 'yes'"),
    "a count as a float": (lambda d: d["accessors"][0].update(count=4.0),
                           "accessor 0's count must be an integer, not 4.0"),
    "a count as a boolean": (lambda d: d["accessors"][0].update(count=True),
                             "accessor 0's count must be an integer, not True"),
    "a name as a number": (lambda d: d["meshes"][0].update(name=5),
                           "mesh 0's name must be a string, not 5"),
    "the version as a number": (lambda d: d["asset"].update(version=2),
                                "not a valid glTF 2.0 binary file (it has no asset.version)"),
    "children as a number": (lambda d: d["nodes"][0].update(children=3),
                             "node 0's children must be a JSON array, not 3"),
    "attributes as an array": (lambda d: d["meshes"][0]["primitives"][0].update(attributes=[0]),
                               "mesh 0 primitive 0's attributes must be a JSON object, not [0]"),
    "a transform's rotation as a string": (
        lambda d: d["materials"][0]["normalTexture"].update(
            extensions={"KHR_texture_transform": {"rotation": "x"}}),
        "material 0's normalTexture KHR_texture_transform's rotation must be a finite "
        "number, not 'x'"),
    "a required field left out": (
        lambda d: d["accessors"][0].update(sparse={"count": 1, "values": {"bufferView": 0}}),
        "accessor 0's sparse has no indices"),
    "a field not read, that pygltflib cannot decode": (
        lambda d: d["materials"][0].update(pbrMetallicRoughness=5),
        "not a valid glTF 2.0 binary file (pygltflib cannot decode it: AttributeError: 'int' "
        "object has no attribute 'items')"),
}


@pytest.mark.parametrize("case", RAW_TYPES)
def test_the_raw_json_types_are_checked_before_pygltflib(tmp_path, case):
    edit, message = RAW_TYPES[case]
    asset = _quad()
    edit(asset.doc)
    _refuses(_glb(tmp_path, asset), message)


def test_what_pygltflib_cannot_decode_in_a_gltf_is_one_line(tmp_path):
    asset = _quad()
    asset.doc["cameras"] = [{"type": "perspective", "perspective": [1.0]}]
    _refuses(_gltf(tmp_path, asset), "not a valid glTF 2.0 file (pygltflib cannot decode it: "
                                     "AttributeError: 'list' object has no attribute 'items')")


# Extensions ---------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["KHR_draco_mesh_compression", "EXT_meshopt_compression",
                                  "KHR_meshopt_compression", "KHR_texture_basisu",
                                  "EXT_texture_webp", "EXT_mesh_gpu_instancing"])
def test_an_unsupported_required_extension_is_named(tmp_path, name):
    asset = _quad()
    asset.doc["extensionsUsed"] = asset.doc["extensionsRequired"] = [name]
    _refuses(_glb(tmp_path, asset), f"requires extension {name!r}, which this reader does "
                                    f"not decode")


def test_every_unsupported_required_extension_is_named(tmp_path):
    asset = _quad()
    asset.doc["extensionsRequired"] = ["KHR_mesh_quantization", "KHR_draco_mesh_compression",
                                       "EXT_texture_webp"]
    _refuses(_glb(tmp_path, asset), "requires extensions 'KHR_draco_mesh_compression' and "
                                    "'EXT_texture_webp', which this reader does not decode")


def test_required_extensions_it_reads_or_may_ignore_load(tmp_path):
    asset = _quad()
    asset.doc["extensionsRequired"] = ["KHR_mesh_quantization", "KHR_texture_transform",
                                       "KHR_materials_unlit", "KHR_lights_punctual"]
    assert len(_load(_glb(tmp_path, asset)).positions) == 4


def test_a_draco_primitive_without_its_fallback_is_named(tmp_path):
    asset = _quad()
    asset.prim["extensions"] = {"KHR_draco_mesh_compression": {"bufferView": 0,
                                                               "attributes": {"POSITION": 0}}}
    del asset.doc["accessors"][asset.prim["attributes"]["POSITION"]]["bufferView"]
    _refuses(_glb(tmp_path, asset), "mesh 0 primitive 0 is compressed with "
                                    "KHR_draco_mesh_compression, which this reader does not "
                                    "decode")


def test_a_draco_primitive_with_its_fallback_reads_the_fallback(tmp_path):
    asset = _quad()
    asset.prim["extensions"] = {"KHR_draco_mesh_compression": {"bufferView": 0,
                                                               "attributes": {"POSITION": 0}}}
    assert np.array_equal(_load(_glb(tmp_path, asset)).positions, QUAD_POSITIONS)


def test_a_meshopt_view_on_a_fallback_buffer_is_named(tmp_path):
    asset = _quad()
    asset.doc["buffers"].append({"byteLength": 48, "extensions": {
        "EXT_meshopt_compression": {"fallback": True}}})
    view = asset.doc["accessors"][asset.prim["attributes"]["POSITION"]]["bufferView"]
    asset.doc["bufferViews"][view]["buffer"] = 1
    asset.doc["bufferViews"][view]["extensions"] = {"EXT_meshopt_compression": {
        "buffer": 0, "byteLength": 20, "byteStride": 12, "count": 4, "mode": "ATTRIBUTES"}}
    _refuses(_glb(tmp_path, asset), f"buffer view {view} is compressed with "
                                    f"EXT_meshopt_compression, which this reader does not "
                                    f"decode")


def test_a_basisu_texture_without_a_fallback_image_is_named(tmp_path):
    asset = _quad()
    asset.doc["textures"] = [{"extensions": {"KHR_texture_basisu": {"source": 0}}}]
    _refuses(_glb(tmp_path, asset), "normal texture: texture 0's image is KTX2 / Basis "
                                    "Universal (KHR_texture_basisu), which this reader does "
                                    "not decode")


def test_a_texture_with_a_fallback_image_reads_it(tmp_path):
    asset = _quad()
    asset.doc["textures"][0]["extensions"] = {"EXT_texture_webp": {"source": 0}}
    assert np.array_equal(_load(_glb(tmp_path, asset)).normal_map, NORMAL_MAP)


@pytest.mark.parametrize("data, message", [
    (_png(fmt="WEBP"), "is WebP (EXT_texture_webp)"),
    (b"\xabKTX 20\xbb\r\n\x1a\n" + bytes(64), "is KTX2 / Basis Universal (KHR_texture_basisu)"),
])
def test_an_image_in_an_extension_format_is_named(tmp_path, data, message):
    asset = _quad()
    asset.doc["images"] = [{"bufferView": asset.view(data), "mimeType": "image/png"}]
    _refuses(_glb(tmp_path, asset), f"normal texture: image 0 {message}, which this reader "
                                    f"does not decode")


# KHR_mesh_quantization ----------------------------------------------------------------------

def test_quantized_attributes_are_read_as_the_spec_has_them(tmp_path):
    positions = np.array([[0, 0, 0], [100, 0, 0], [100, 100, 0], [0, 100, 0]], dtype=np.int16)
    normals = np.tile(np.array([0, 0, 127], dtype=np.int8), (4, 1))
    tangents = np.tile(np.array([-128, 0, 0, 127], dtype=np.int8), (4, 1))
    uvs = np.array([[0, 65535], [65535, 65535], [65535, 32768], [0, 0]], dtype=np.uint16)
    asset = _quad(positions=positions, normals=normals, tangents=tangents, uvs=uvs,
                  normalized={"NORMAL", "TANGENT", "TEXCOORD_0"})
    asset.doc["extensionsRequired"] = ["KHR_mesh_quantization"]
    asset.doc["nodes"][0]["scale"] = [0.01, 0.01, 0.01]
    mesh = _load(_glb(tmp_path, asset))
    assert np.allclose(mesh.positions, QUAD_POSITIONS, rtol=0, atol=FLOAT_IDENTITY)
    assert np.array_equal(mesh.normals, np.tile([0.0, 0, 1], (4, 1)))
    # -128 / 127 is clamped to -1: the tangent is -x, its handedness +1.
    assert np.array_equal(mesh.tangents, np.tile([-1.0, 0, 0, 1], (4, 1)))
    assert mesh.uvs[2, 1] == 32768 / 65535 and mesh.uvs[1].tolist() == [1.0, 1.0]


def test_normalized_float_is_refused(tmp_path):
    asset = _quad()
    asset.doc["accessors"][0]["normalized"] = True
    _refuses(_glb(tmp_path, asset), "mesh 0 primitive 0 POSITION: accessor 0 is normalized "
                                    "FLOAT, which glTF does not allow")


# KHR_texture_transform ----------------------------------------------------------------------

def _transform_matrix(offset, rotation, scale):
    """The extension's matrix, translation x rotation x scale, the rotation counter-clockwise
    in UV space (v down) as the README's text and the Khronos sample viewer have it (the
    README's GLSL listing is its transpose: KhronosGroup/glTF#1563)."""
    t = np.array([[1, 0, offset[0]], [0, 1, offset[1]], [0, 0, 1]])
    c, s = math.cos(rotation), math.sin(rotation)
    r = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    return t @ r @ np.diag([scale[0], scale[1], 1])


def _transformed(tmp_path, name, tangents=True, **transform):
    asset = _quad(tangents=tangents)
    asset.doc["materials"][0]["normalTexture"]["extensions"] = {
        "KHR_texture_transform": transform}
    path = _glb(tmp_path, asset, name)
    return _load(path) if tangents is not None else load_gltf(path)


def test_texture_transform_moves_the_uvs(tmp_path):
    transform = {"offset": [0.25, -0.5], "rotation": 0.3, "scale": [2.0, 0.5]}
    mesh = _transformed(tmp_path, "moved.glb", **transform)
    m = _transform_matrix(**transform)
    expected = (np.concatenate([QUAD_UVS, np.ones((4, 1))], axis=1) @ m.T)[:, :2]
    assert np.allclose(mesh.uvs, expected, rtol=0, atol=FLOAT_IDENTITY)


def test_texture_transform_texcoord_overrides_the_texture_info(tmp_path):
    asset = _quad(uv1=QUAD_UVS * 3)
    asset.doc["materials"][0]["normalTexture"]["extensions"] = {
        "KHR_texture_transform": {"texCoord": 1}}
    assert np.array_equal(_load(_glb(tmp_path, asset)).uvs, QUAD_UVS * 3)


def test_a_quarter_turn_of_the_uvs_turns_the_frame(tmp_path):
    # u' = v, v' = -u: u' grows down the square (-y), up the image (-v') is +x.
    mesh = _transformed(tmp_path, "turned.glb", rotation=math.pi / 2)
    assert np.allclose(mesh.tangents, np.tile([0.0, -1, 0, 1], (4, 1)), rtol=0,
                       atol=FLOAT_IDENTITY)


@pytest.mark.parametrize("transform", [
    {"rotation": 0.7, "scale": [2.0, 2.0]},
    {"scale": [-1.0, 1.0]},
    {"scale": [1.0, -3.0], "offset": [0.5, 0.5]},
    {"rotation": -2.0, "scale": [-0.5, 0.5]},
    {"rotation": 1.1, "scale": [3.0, 0.25]},
])
def test_the_files_frame_turns_as_mikktspace_on_the_transformed_uvs(tmp_path, transform):
    ours = _transformed(tmp_path, "given.glb", **transform).tangents
    with pytest.warns(SceneWarning):
        made = _transformed(tmp_path, "made.glb", tangents=None, **transform).tangents
    assert np.allclose(ours, made, rtol=0, atol=FLOAT_IDENTITY)
    expected_w = 1.0 if np.prod(transform["scale"]) > 0 else -1.0
    assert (ours[:, 3] == expected_w).all()


def test_a_singular_texture_transform_is_refused(tmp_path):
    asset = _quad()
    asset.doc["materials"][0]["normalTexture"]["extensions"] = {
        "KHR_texture_transform": {"scale": [0, 1]}}
    _refuses(_glb(tmp_path, asset), "material 0's normalTexture KHR_texture_transform scale "
                                    "[0.0, 1.0] is singular")


# normalTexture.texCoord ---------------------------------------------------------------------

def test_texcoord_1_gives_the_uvs_and_the_mikktspace_frame(tmp_path):
    turned = QUAD_UVS[:, ::-1].copy()     # u down the square (-y), v along +x: mirrored
    asset = _quad(tangents=None, uv1=turned)
    asset.doc["materials"][0]["normalTexture"]["texCoord"] = 1
    with pytest.warns(SceneWarning):
        mesh = load_gltf(_glb(tmp_path, asset))
    assert np.array_equal(mesh.uvs, turned)
    expected = mikktspace_tangents(QUAD_POSITIONS, np.tile([0.0, 0, 1], (4, 1)), turned,
                                   QUAD_TRIANGLES)
    assert np.array_equal(mesh.tangents, expected)
    assert np.allclose(expected, np.tile([0.0, -1, 0, -1], (4, 1)), atol=FLOAT_IDENTITY)


def test_a_missing_texcoord_n_is_named(tmp_path):
    asset = _quad()
    asset.doc["materials"][0]["normalTexture"]["texCoord"] = 1
    _refuses(_glb(tmp_path, asset), "mesh 0 primitive 0 has no TEXCOORD_1 attribute (the "
                                    "normal map needs UVs)")


def test_normal_scale_is_carried(tmp_path):
    asset = _quad()
    asset.doc["materials"][0]["normalTexture"]["scale"] = 0.5
    assert _load(_glb(tmp_path, asset)).normal_scale == 0.5


# .gltf files, their URIs --------------------------------------------------------------------

def test_a_gltf_with_external_files_loads_like_the_glb(tmp_path):
    asset = _quad()
    path = _gltf(tmp_path, asset, bin_name="quad data.bin", image_name="normal map #1.png")
    assert '"quad%20data.bin"' in Path(path).read_text()
    mesh, glb = _load(path), _load(_glb(tmp_path, asset))
    assert np.array_equal(mesh.positions, glb.positions)
    assert np.array_equal(mesh.normal_map, NORMAL_MAP)
    assert load_scene(path).name == "quad"


def test_a_gltf_with_data_uris_loads(tmp_path):
    mesh = _load(_gltf(tmp_path, _quad(), image_name="unused", data_uris=True))
    assert np.array_equal(mesh.tangents[:, :3], np.tile([1.0, 0, 0], (4, 1)))
    assert np.array_equal(mesh.normal_map, NORMAL_MAP)


@pytest.mark.parametrize("uri, message", [
    ("/etc/passwd", "buffer 0's uri '/etc/passwd' is an absolute path; only data: URIs and "
                    "paths relative to the asset's folder are read"),
    ("C:/quad.bin", "buffer 0's uri 'C:/quad.bin' is an absolute path; only data: URIs and "
                    "paths relative to the asset's folder are read"),
    ("../quad.bin", "buffer 0's uri '../quad.bin' leaves the asset's folder"),
    ("%2Fetc%2Fpasswd", "buffer 0's uri '%2Fetc%2Fpasswd' leaves the asset's folder"),
    ("sub/%2E%2E/../quad.bin", "buffer 0's uri 'sub/%2E%2E/../quad.bin' leaves the asset's "
                               "folder"),
    ("https://example.com/quad.bin", "buffer 0's uri 'https://example.com/quad.bin' has the "
                                     "scheme 'https'; only data: URIs and paths relative to "
                                     "the asset's folder are read"),
    ("quad.bin?v=2", "buffer 0's uri 'quad.bin?v=2' has a query or fragment ('?' or '#'); a "
                     "file path is expected"),
    ("other%20quad.bin", "buffer 0's file 'other quad.bin' cannot be read (No such file or "
                         "directory)"),
    ("data:application/octet-stream;base64,@@@@", "buffer 0's data URI is not valid base64 "
                                                  "(Only base64 data is allowed)"),
])
def test_a_buffer_uri_outside_the_asset_or_missing_is_named(tmp_path, uri, message):
    path = _gltf(tmp_path, _quad())
    (tmp_path / "quad.bin").write_bytes(b"\0" * 4096)       # there, but outside the folder
    doc = json.loads(Path(path).read_text())
    doc["buffers"][0]["uri"] = uri
    Path(path).write_text(json.dumps(doc))
    _refuses(path, message)


def test_a_link_out_of_the_asset_folder_is_refused(tmp_path):
    path = _gltf(tmp_path, _quad())
    outside = tmp_path / "elsewhere.bin"
    outside.write_bytes((Path(path).parent / "quad.bin").read_bytes())
    os.symlink(outside, Path(path).parent / "link.bin")
    doc = json.loads(Path(path).read_text())
    doc["buffers"][0]["uri"] = "link.bin"
    Path(path).write_text(json.dumps(doc))
    _refuses(path, "buffer 0's uri 'link.bin' leaves the asset's folder")


def test_a_missing_image_file_is_named(barrel_gltf, tmp_path):
    gltf = copy.deepcopy(barrel_gltf)
    gltf.images[0].bufferView = None
    gltf.images[0].uri = "barrel_normal.png"
    path = str(tmp_path / "edited.glb")
    gltf.save_binary(path)
    _refuses(path, "normal texture: image 0's file 'barrel_normal.png' cannot be read (No "
                   "such file or directory)")


def test_a_short_external_buffer_is_named(tmp_path):
    asset = _quad()
    path = _gltf(tmp_path, asset)
    length = len(asset.blob)
    (Path(path).parent / "quad.bin").write_bytes(bytes(asset.blob[:100]))
    _refuses(path, f"buffer 0 declares {length} bytes but its file 'quad.bin' holds 100")


# Lengths and indices ------------------------------------------------------------------------

def _position_view(doc):
    return doc["bufferViews"][doc["accessors"][0]["bufferView"]]


def _indices(doc):
    return doc["accessors"][doc["meshes"][0]["primitives"][0]["indices"]]


def _no_bufferview(doc, index):
    del doc["accessors"][index]["bufferView"]


#: (edit of the quad's document, the message), every length and index check.
BROKEN = {
    "buffer longer than the chunk": (
        lambda d: d["buffers"][0].update(byteLength=100000),
        "buffer 0 declares 100000 bytes but the binary chunk holds {chunk}"),
    "view past its buffer": (
        lambda d: _position_view(d).update(byteOffset=1000000),
        "buffer view 0 (bytes 1000000 to 1000048) runs past the end of buffer 0 ({blob} "
        "bytes)"),
    "accessor past its view, with a stride": (
        lambda d: _position_view(d).update(byteStride=16),
        "mesh 0 primitive 0 POSITION: accessor 0 (4 elements of 12 bytes from byte 0, stride "
        "16) runs past the end of buffer view 0 (48 bytes)"),
    "stride under the element": (
        lambda d: _position_view(d).update(byteStride=8),
        "mesh 0 primitive 0 POSITION: accessor 0: buffer view 0's byteStride 8 is less than "
        "its 12-byte elements"),
    "a count the bytes cannot back": (
        lambda d: d["accessors"][0].update(count=10 ** 12),
        "mesh 0 primitive 0 POSITION: accessor 0 (1000000000000 elements of 12 bytes from "
        "byte 0, stride 12) runs past the end of buffer view 0 (48 bytes)"),
    "zero count": (
        lambda d: d["accessors"][0].update(count=0),
        "mesh 0 primitive 0 POSITION: accessor 0's count must be an integer >= 1, not 0"),
    "positions not stored": (
        lambda d: _no_bufferview(d, 0),
        "mesh 0 primitive 0 POSITION: accessor 0 has no buffer view, so its 4 elements are "
        "not stored in the file"),
    "normals of another count, unstored": (
        lambda d: (_no_bufferview(d, 1), d["accessors"][1].update(count=10 ** 12)),
        "mesh 0 primitive 0 NORMAL: accessor 1 has 1000000000000 elements; POSITION has 4"),
    "a normal of the wrong type": (
        lambda d: d["accessors"][1].update(type="VEC2"),
        "mesh 0 primitive 0 NORMAL: accessor 1 must be VEC3, not 'VEC2'"),
    "float indices": (
        lambda d: _indices(d).update(componentType=5126),
        "mesh 0 primitive 0 indices: accessor 4 must be UNSIGNED_BYTE, UNSIGNED_SHORT or "
        "UNSIGNED_INT, not FLOAT"),
    "unknown component type": (
        lambda d: d["accessors"][0].update(componentType=5130),
        "mesh 0 primitive 0 POSITION: accessor 0 has an unknown componentType 5130"),
    "scene": (lambda d: d.update(scene=3), "the default scene: scene 3 does not exist"),
    "scene node": (lambda d: d["scenes"][0].update(nodes=[4]), "scene 0: node 4 does not exist"),
    "child": (lambda d: d["nodes"][0].update(children=[9]),
              "node 0's children: node 9 does not exist"),
    "mesh": (lambda d: d["nodes"][0].update(mesh=5), "node 0: mesh 5 does not exist"),
    "material": (lambda d: d["meshes"][0]["primitives"][0].update(material=4),
                 "mesh 0 primitive 0: material 4 does not exist"),
    "texture": (lambda d: d["materials"][0]["normalTexture"].update(index=7),
                "material 0's normalTexture: texture 7 does not exist"),
    "no texture index": (lambda d: d["materials"][0]["normalTexture"].pop("index"),
                         "material 0's normalTexture has no index"),
    "image": (lambda d: d["textures"][0].update(source=3),
              "normal texture (texture 0): image 3 does not exist"),
    "accessor": (lambda d: d["meshes"][0]["primitives"][0]["attributes"].update(POSITION=42),
                 "mesh 0 primitive 0 POSITION: accessor 42 does not exist"),
    "buffer view": (lambda d: d["accessors"][0].update(bufferView=17),
                    "mesh 0 primitive 0 POSITION: accessor 0: buffer view 17 does not exist"),
    "buffer": (lambda d: _position_view(d).update(buffer=2), "buffer view 0: buffer 2 does "
                                                             "not exist"),
    "an index that is not an integer": (
        lambda d: d["meshes"][0]["primitives"][0]["attributes"].update(POSITION=1.5),
        "mesh 0 primitive 0 POSITION: accessor index 1.5 is not an integer"),
    "a vertex index out of range": (
        lambda d: _indices(d).update(bufferView=d["accessors"][0]["bufferView"],
                                     componentType=5125, count=12),
        "mesh 0 primitive 0 indices must be below its 4 vertices"),
    "image with both uri and view": (
        lambda d: d["images"][0].update(uri="x.png"),
        "normal texture: image 0 must have one of uri and bufferView, not both"),
}


@pytest.mark.parametrize("case", BROKEN)
def test_every_length_and_index_is_checked(tmp_path, case):
    edit, message = BROKEN[case]
    asset = _quad()
    edit(asset.doc)
    _refuses(_glb(tmp_path, asset), message.format(blob=len(asset.blob),
                                                   chunk=len(asset.blob) + -len(asset.blob) % 4))


@pytest.mark.parametrize("cut, why", [(45, "image file is truncated"),
                                     (35, "its PNG or JPEG header is broken")])
def test_undecodable_texture_is_named(tmp_path, cut, why):
    asset = _quad()
    asset.doc["images"] = [{"bufferView": asset.view(_png()[:cut]), "mimeType": "image/png"}]
    _refuses(_glb(tmp_path, asset), f"normal texture: image 0 cannot be decoded ({why})")


def test_an_image_neither_png_nor_jpeg_is_named(barrel_gltf, tmp_path):
    gltf = copy.deepcopy(barrel_gltf)
    gltf.images[0].bufferView = 0      # the positions' bytes
    path = str(tmp_path / "edited.glb")
    gltf.save_binary(path)
    _refuses(path, "normal texture: image 0 is neither PNG nor JPEG")


# Sparse accessors ---------------------------------------------------------------------------

def _sparse(asset, at, values):
    return {"count": len(at),
            "indices": {"bufferView": asset.view(np.asarray(at, np.uint16).tobytes()),
                        "componentType": 5123},
            "values": {"bufferView": asset.view(np.asarray(values, np.float32).tobytes())}}


def test_sparse_accessors_substitute_their_values(tmp_path):
    asset = _quad()
    asset.doc["accessors"][0]["sparse"] = _sparse(asset, [2], [[2.0, 2, 0]])
    uvs = asset.doc["accessors"][asset.prim["attributes"]["TEXCOORD_0"]]
    del uvs["bufferView"]           # zeros, but for the sparse values
    uvs["sparse"] = _sparse(asset, [1, 3], [[0.5, 0.25], [1.0, 1.0]])
    mesh = _load(_glb(tmp_path, asset))
    assert mesh.positions[2].tolist() == [2.0, 2.0, 0.0]
    assert mesh.uvs.tolist() == [[0, 0], [0.5, 0.25], [0, 0], [1, 1]]


@pytest.mark.parametrize("at, message", [
    ([3, 1], "indices are not strictly increasing"),
    ([1, 4], "index 4 is not below its 4 elements"),
])
def test_bad_sparse_indices_are_named(tmp_path, at, message):
    asset = _quad()
    asset.doc["accessors"][0]["sparse"] = _sparse(asset, at, np.zeros((2, 3)))
    _refuses(_glb(tmp_path, asset), f"mesh 0 primitive 0 POSITION: accessor 0's sparse "
                                    f"{message}")


# Nodes --------------------------------------------------------------------------------------

def _two_nodes(doc, first, second):
    doc["nodes"] = [first, second]


NODES = {
    "a cycle": (
        lambda d: _two_nodes(d, {"children": [1]}, {"children": [0], "mesh": 0}),
        "the nodes form a cycle: node 0 -> node 1 -> node 0 (each a child of the one before)"),
    "a node its own child": (
        lambda d: d["nodes"][0].update(children=[0]),
        "the nodes form a cycle: node 0 -> node 0 (each a child of the one before)"),
    "two parents": (
        lambda d: d["nodes"].extend([{"children": [0]}, {"children": [0]}]),
        "node 0 is reached twice: it is a child of node 1 and of node 2"),
    "a root that is a child": (
        lambda d: d["nodes"].append({"children": [0]}),
        "node 0 is reached twice: it is a child of node 1 and scene 0 lists it as a root"),
    "a root listed twice": (
        lambda d: d["scenes"][0].update(nodes=[0, 0]),
        "node 0 is reached twice: scene 0 lists it twice"),
    "a matrix of 12": (
        lambda d: d["nodes"][0].update(matrix=[1.0] * 12),
        "node 0's matrix must be 16 finite numbers, not [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, "
        "1.0, 1.0, 1.0, 1.0, 1.0]"),
    "a long matrix": (
        lambda d: d["nodes"][0].update(matrix=list(range(1000))),
        "node 0's matrix must be 16 finite numbers, not [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, "
        "11, 12, 13, 14, 15, 16..."),
    "a projective matrix": (
        lambda d: d["nodes"][0].update(matrix=[1, 0, 0, 0.5, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]),
        "node 0's matrix is not affine (its last row is [0.5, 0.0, 0.0, 1.0], not "
        "[0, 0, 0, 1])"),
    "a singular matrix": (
        lambda d: d["nodes"][0].update(matrix=[1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]),
        "node 0's matrix is singular, so its normals cannot be transformed"),
    "a NaN translation": (
        lambda d: d["nodes"][0].update(translation=[float("nan"), 0, 0]),
        "node 0's translation must be 3 finite numbers, not [nan, 0, 0]"),
    "an infinite scale": (
        lambda d: d["nodes"][0].update(scale=[float("inf"), 1, 1]),
        "node 0's scale must be 3 finite numbers, not [inf, 1, 1]"),
    "a zero scale": (
        lambda d: d["nodes"][0].update(scale=[1, 0, 1]),
        "node 0's scale [1.0, 0.0, 1.0] is singular (a zero), so its normals cannot be "
        "transformed"),
    "a zero rotation": (
        lambda d: d["nodes"][0].update(rotation=[0, 0, 0, 0]),
        "node 0's rotation [0.0, 0.0, 0.0, 0.0] is not a unit quaternion (its length is 0)"),
    "a rotation of length 2": (
        lambda d: d["nodes"][0].update(rotation=[0, 0, 0, 2]),
        "node 0's rotation [0.0, 0.0, 0.0, 2.0] is not a unit quaternion (its length is 2)"),
    "an overflowing hierarchy": (
        lambda d: _two_nodes(d, {"children": [1], "scale": [1e200] * 3},
                             {"mesh": 0, "scale": [1e200] * 3}),
        "node 1's world transform is not finite (its ancestors' transforms overflow)"),
}


@pytest.mark.parametrize("case", NODES)
def test_every_node_is_checked(tmp_path, case):
    edit, message = NODES[case]
    asset = _quad()
    edit(asset.doc)
    _refuses(_glb(tmp_path, asset), message)


def test_a_mirroring_node_flips_the_winding_and_the_handedness(tmp_path):
    asset = _quad()
    asset.doc["nodes"][0]["scale"] = [-1, 1, 1]
    mesh = _load(_glb(tmp_path, asset))
    assert np.array_equal(mesh.positions, QUAD_POSITIONS * [-1, 1, 1])
    assert np.array_equal(mesh.triangles, QUAD_TRIANGLES[:, ::-1])
    assert np.array_equal(mesh.normals, np.tile([0.0, 0, 1], (4, 1)))
    # T goes to -x; B stays up the image (+y) = w N x T with w = -1.
    assert np.array_equal(mesh.tangents, np.tile([-1.0, 0, 0, -1], (4, 1)))


@pytest.mark.parametrize("name", ["POSITION", "NORMAL", "TANGENT", "TEXCOORD_0"])
def test_a_non_finite_attribute_is_named(tmp_path, name):
    asset = _quad()
    accessor = asset.doc["accessors"][asset.prim["attributes"][name]]
    view = asset.doc["bufferViews"][accessor["bufferView"]]
    row = view["byteLength"] // 4
    start = view["byteOffset"] + 2 * row
    asset.blob[start:start + 4] = struct.pack("<f", math.nan)
    _refuses(_glb(tmp_path, asset), f"mesh 0 primitive 0 {name} has a non-finite value at "
                                    f"vertex 2")


# Degenerate meshes --------------------------------------------------------------------------

def test_a_mesh_of_zero_area_triangles_is_refused(tmp_path):
    asset = _quad(indices=[[0, 0, 1], [2, 3, 3]])
    _refuses(_glb(tmp_path, asset), "no triangle is left to draw: every triangle of mesh 0 "
                                    "primitive 0 has zero area")


def test_a_primitive_of_zero_area_triangles_is_left_out(tmp_path):
    asset = _quad()
    flat = copy.deepcopy(asset.prim)
    flat["indices"] = asset.accessor(np.array([0, 0, 1], dtype=np.uint16))
    asset.doc["meshes"][0]["primitives"].append(flat)
    path = _glb(tmp_path, asset)
    with pytest.warns(SceneWarning) as caught:
        mesh = load_gltf(path)
    assert [str(w.message) for w in caught] == [
        f"{path}: left out mesh 0 primitive 1 (every triangle has zero area)"]
    assert np.array_equal(mesh.triangles, QUAD_TRIANGLES)


# The barrel, edited -------------------------------------------------------------------------

def _edited(barrel_gltf, tmp_path, edit, name="edited.glb"):
    gltf = copy.deepcopy(barrel_gltf)
    edit(gltf)
    path = tmp_path / name
    gltf.save_binary(str(path))
    return str(path)


def test_lacking_normals_is_named(barrel_gltf, tmp_path):
    def edit(g):
        g.meshes[0].primitives[0].attributes.NORMAL = None
    path = _edited(barrel_gltf, tmp_path, edit)
    _refuses(path, "mesh 'Cylinder.015' primitive 0 has no NORMAL attribute (vertex normals "
                   "are needed)")


def test_lacking_uvs_is_named(barrel_gltf, tmp_path):
    def edit(g):
        g.meshes[0].primitives[0].attributes.TEXCOORD_0 = None
    path = _edited(barrel_gltf, tmp_path, edit)
    _refuses(path, "mesh 'Cylinder.015' primitive 0 has no TEXCOORD_0 attribute (the normal "
                   "map needs UVs)")


def test_no_normal_map_is_named(barrel_gltf, tmp_path):
    def edit(g):
        g.materials[0].normalTexture = None
    path = _edited(barrel_gltf, tmp_path, edit)
    _refuses(path, "no triangle primitive has a material with a normal texture "
                   "(normalTexture)")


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
    _load(BARREL)


def test_a_glb_path_is_a_scene_and_an_unknown_name_is_refused():
    assert load_scene(str(BARREL)).name == "barrel"
    with pytest.raises(UserError, match=r"^unknown scene 'bareel'; expected one of barrel, "
                                        r"sphere, floor, torus or a glTF file \(\.glb or "
                                        r"\.gltf\); did you mean 'barrel'\?$"):
        load_scene("bareel")
