"""glTF 2.0 binary files (.glb) to a :class:`~scenes.mesh.Mesh`, read with pygltflib.

Every triangle primitive of the default scene's meshes, placed by its nodes' transforms, whose
material has a normal texture (the texture that most triangles use, where there are several;
a warning names what is left out). A file that is not glTF, a primitive without normals or
texture coordinates, or a normal texture that cannot be found or decoded is one
:class:`~models.errors.UserError` line naming the file and what is missing. A mesh without
tangents gets MikkTSpace tangents (:mod:`scenes.mikktspace`) and a :class:`SceneWarning`.
"""

import io
import struct
import warnings

import numpy as np
from PIL import Image, UnidentifiedImageError
import pygltflib

from models.errors import UserError
from .mesh import Mesh
from .mikktspace import mikktspace_tangents

__all__ = ["load_glb", "SceneWarning"]

_COMPONENTS = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16,
               5125: np.uint32, 5126: np.float32}
_WIDTHS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
_TRIANGLES = 4


class SceneWarning(UserWarning):
    """Something a scene file lacks that was made up for it (tangents), or left out."""


def _parse(path):
    try:
        with open(path, "rb") as file:
            data = file.read()
    except OSError as error:
        raise UserError(f"cannot read scene file {str(path)!r}: {error.strerror}") from None
    if len(data) < 12 or data[:4] != b"glTF":
        raise UserError(f"{path}: not a glTF binary file (it does not start with 'glTF')")
    version = struct.unpack("<I", data[4:8])[0]
    if version != 2:
        raise UserError(f"{path}: glTF binary version must be 2, not {version}")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")     # pygltflib's notes on unknown chunks
            gltf = pygltflib.GLTF2.load_from_bytes(data)
    except (ValueError, KeyError, TypeError, struct.error, UnicodeDecodeError) as error:
        # json.JSONDecodeError is a ValueError: a truncated or corrupt JSON chunk.
        raise UserError(f"{path}: not a valid glTF 2.0 binary file ({error})") from None
    if gltf is None or gltf.binary_blob() is None:
        raise UserError(f"{path}: not a valid glTF 2.0 binary file (no JSON or BIN chunk)")
    return gltf


class _Reader:
    def __init__(self, path, gltf):
        self.path, self.gltf = path, gltf
        self.blob = gltf.binary_blob()

    def fail(self, what):
        raise UserError(f"{self.path}: {what}")

    def view_bytes(self, index):
        views = self.gltf.bufferViews
        if index is None or not 0 <= index < len(views):
            self.fail(f"buffer view {index} does not exist")
        view = views[index]
        if view.buffer != 0:
            self.fail(f"buffer view {index} is in buffer {view.buffer}; only the GLB's own "
                      f"buffer 0 is read")
        start = view.byteOffset or 0
        if start + view.byteLength > len(self.blob):
            self.fail(f"buffer view {index} runs past the end of the binary chunk")
        return self.blob[start:start + view.byteLength], view.byteStride

    def accessor(self, index, what):
        accessors = self.gltf.accessors
        if index is None or not 0 <= index < len(accessors):
            self.fail(f"{what}: accessor {index} does not exist")
        acc = accessors[index]
        if acc.sparse is not None:
            self.fail(f"{what}: sparse accessor {index} is not supported")
        if acc.bufferView is None or acc.componentType not in _COMPONENTS \
                or acc.type not in _WIDTHS:
            self.fail(f"{what}: accessor {index} has no data or an unknown type")
        data, stride = self.view_bytes(acc.bufferView)
        dtype = np.dtype(_COMPONENTS[acc.componentType]).newbyteorder("<")
        width = _WIDTHS[acc.type]
        stride = stride or dtype.itemsize * width
        offset = acc.byteOffset or 0
        need = offset + (acc.count - 1) * stride + dtype.itemsize * width if acc.count else 0
        if need > len(data):
            self.fail(f"{what}: accessor {index} runs past its buffer view")
        array = np.ndarray((acc.count, width), dtype=dtype, buffer=data, offset=offset,
                           strides=(stride, dtype.itemsize))
        array = array.astype(np.float64)
        if acc.normalized and dtype.kind in "iu":
            array = np.maximum(array / np.iinfo(dtype).max, -1.0)
        return array

    def image(self, texture_index, what):
        textures, images = self.gltf.textures, self.gltf.images
        if not 0 <= texture_index < len(textures):
            self.fail(f"{what}: texture {texture_index} does not exist")
        source = textures[texture_index].source
        if source is None or not 0 <= source < len(images):
            self.fail(f"{what}: texture {texture_index}'s image {source} is missing")
        image = images[source]
        if image.bufferView is None:
            self.fail(f"{what}: image {source} is not embedded in the file (uri "
                      f"{image.uri!r}); only a GLB's own images are read")
        data, _ = self.view_bytes(image.bufferView)
        try:
            with Image.open(io.BytesIO(data)) as picture:
                return np.asarray(picture.convert("RGB"), dtype=np.uint8)
        except (UnidentifiedImageError, OSError) as error:
            self.fail(f"{what}: image {source} cannot be decoded ({error})")


def _node_matrix(node):
    if node.matrix:
        return np.array(node.matrix, dtype=np.float64).reshape(4, 4).T     # column-major
    m = np.eye(4)
    if node.scale:
        m = m @ np.diag([*node.scale, 1.0])
    if node.rotation:
        x, y, z, w = node.rotation
        r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        rot = np.eye(4)
        rot[:3, :3] = r
        m = rot @ m
    if node.translation:
        move = np.eye(4)
        move[:3, 3] = node.translation
        m = move @ m
    return m


def _mesh_instances(gltf):
    """(mesh index, world matrix) of every node with a mesh in the default scene."""
    nodes = gltf.nodes
    if gltf.scenes:
        scene = gltf.scenes[gltf.scene or 0]
        roots = list(scene.nodes or [])
    else:
        children = {c for node in nodes for c in (node.children or [])}
        roots = [i for i in range(len(nodes)) if i not in children]
    out, stack = [], [(i, np.eye(4)) for i in roots]
    while stack:
        index, parent = stack.pop()
        node = nodes[index]
        world = parent @ _node_matrix(node)
        if node.mesh is not None:
            out.append((node.mesh, world))
        stack.extend((c, world) for c in (node.children or []))
    return out


def load_glb(path):
    """The mesh of a glTF 2.0 binary file, in world space.

    Raises
    ------
    models.errors.UserError
        The file cannot be read, is not glTF 2.0, or its mesh lacks what a scene needs.

    Warns
    -----
    SceneWarning
        The mesh has no tangents (MikkTSpace tangents are made), or primitives are left out.
    """
    path = str(path)
    gltf = _parse(path)
    reader = _Reader(path, gltf)
    instances = _mesh_instances(gltf)
    if not instances:
        reader.fail("the scene has no mesh")
    prims, skipped = [], []
    for mesh_index, world in instances:
        mesh = gltf.meshes[mesh_index]
        for k, prim in enumerate(mesh.primitives):
            what = f"mesh {mesh.name or mesh_index!r} primitive {k}"
            if (prim.mode if prim.mode is not None else _TRIANGLES) != _TRIANGLES:
                skipped.append(f"{what} (not triangles)")
                continue
            material = (gltf.materials[prim.material]
                        if prim.material is not None and prim.material < len(gltf.materials)
                        else None)
            texture = material.normalTexture if material is not None else None
            if texture is None:
                skipped.append(f"{what} (no normal texture)")
                continue
            prims.append((what, prim, world, texture))
    if not prims:
        reader.fail("no triangle primitive has a material with a normal texture "
                    "(normalTexture)")
    counts = {}
    for what, prim, world, texture in prims:
        counts[texture.index] = counts.get(texture.index, 0) + 1
    chosen = max(counts, key=counts.get)
    skipped += [f"{what} (another normal texture)" for what, _, _, t in prims
                if t.index != chosen]
    prims = [p for p in prims if p[3].index == chosen]
    if skipped:
        warnings.warn(f"{path}: left out {', '.join(skipped)}", SceneWarning, stacklevel=2)
    parts = [_primitive(reader, what, prim, world) for what, prim, world, _ in prims]
    texture = prims[0][3]
    if (texture.texCoord or 0) != 0:
        reader.fail(f"the normal texture uses TEXCOORD_{texture.texCoord}; only TEXCOORD_0 "
                    f"is read")
    normal_map = reader.image(texture.index, "normal texture")
    base = 0
    merged = {key: [] for key in ("positions", "normals", "uvs", "tangents", "triangles")}
    missing_tangents = []
    for (what, _, _, _), part in zip(prims, parts):
        if part["tangents"] is None:
            missing_tangents.append(what)
            part["tangents"] = mikktspace_tangents(part["positions"], part["normals"],
                                                   part["uvs"], part["triangles"])
        for key in ("positions", "normals", "uvs", "tangents"):
            merged[key].append(part[key])
        merged["triangles"].append(part["triangles"] + base)
        base += len(part["positions"])
    if missing_tangents:
        warnings.warn(f"{path}: {', '.join(missing_tangents)} has no TANGENT attribute; "
                      f"using MikkTSpace tangents", SceneWarning, stacklevel=2)
    name = gltf.meshes[instances[0][0]].name or "mesh"
    return Mesh(name=name, normal_map=normal_map,
                normal_scale=float(texture.scale if texture.scale is not None else 1.0),
                **{key: np.concatenate(value) for key, value in merged.items()})


def _primitive(reader, what, prim, world):
    attrs = prim.attributes
    if attrs.POSITION is None:
        reader.fail(f"{what} has no POSITION attribute")
    if attrs.NORMAL is None:
        reader.fail(f"{what} has no NORMAL attribute (vertex normals are needed)")
    if attrs.TEXCOORD_0 is None:
        reader.fail(f"{what} has no TEXCOORD_0 attribute (the normal map needs UVs)")
    positions = reader.accessor(attrs.POSITION, f"{what} POSITION")
    normals = reader.accessor(attrs.NORMAL, f"{what} NORMAL")
    uvs = reader.accessor(attrs.TEXCOORD_0, f"{what} TEXCOORD_0")
    count = len(positions)
    for name, array, width in (("NORMAL", normals, 3), ("TEXCOORD_0", uvs, 2)):
        if array.shape != (count, width):
            reader.fail(f"{what} {name} must be {count} VEC{width}, not {array.shape}")
    tangents = None
    if attrs.TANGENT is not None:
        tangents = reader.accessor(attrs.TANGENT, f"{what} TANGENT")
        if tangents.shape != (count, 4):
            reader.fail(f"{what} TANGENT must be {count} VEC4, not {tangents.shape}")
    if prim.indices is not None:
        indices = reader.accessor(prim.indices, f"{what} indices").reshape(-1)
    else:
        indices = np.arange(count, dtype=np.float64)
    if len(indices) % 3 or len(indices) == 0:
        reader.fail(f"{what} has {len(indices)} indices, not a positive multiple of 3")
    triangles = indices.astype(np.int64).reshape(-1, 3)
    if triangles.min() < 0 or triangles.max() >= count:
        reader.fail(f"{what} indices must be below its {count} vertices")
    linear = world[:3, :3]
    normal_matrix = np.linalg.inv(linear).T
    mirrored = np.linalg.det(linear) < 0
    if mirrored:
        triangles = triangles[:, ::-1].copy()       # a mirroring node flips the winding
    out_normals = _unit(normals @ normal_matrix.T, f"{what} NORMAL", reader)
    if tangents is not None:
        xyz = tangents[:, :3] @ linear.T
        # Keep T in the plane of N (an unnormalized or skewed export).
        xyz -= out_normals * np.sum(xyz * out_normals, axis=1, keepdims=True)
        tangents = np.concatenate([_unit(xyz, f"{what} TANGENT", reader),
                                   np.where((tangents[:, 3:] < 0) != mirrored, -1.0, 1.0)],
                                  axis=1)
    return {"positions": positions @ linear.T + world[:3, 3], "normals": out_normals,
            "uvs": uvs, "tangents": tangents, "triangles": triangles}


def _unit(v, what, reader):
    length = np.linalg.norm(v, axis=1, keepdims=True)
    if not (length > 0).all():
        reader.fail(f"{what} has a zero vector at vertex {int(np.argmin(length))}")
    return v / length
