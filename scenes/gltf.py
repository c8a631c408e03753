"""glTF 2.0 files (.glb, or .gltf with its buffers and images in data: URIs or in files
beside it) to a :class:`~scenes.mesh.Mesh`.

Every triangle primitive of the default scene's meshes, placed by its nodes' transforms, whose
material has a normal texture (the texture that most triangles use, with one
``normalTexture.scale``, where there are several; a warning names what is left out). The
UVs are the normal texture's ``TEXCOORD_n`` (``normalTexture.texCoord``), through its
KHR_texture_transform where it has one. A mesh without tangents gets MikkTSpace tangents
(:mod:`scenes.mikktspace`) on those UVs and a :class:`SceneWarning`.

The file is read with pygltflib (the GLB container, and the JSON into its object model) and is
untrusted: the JSON's types are checked before pygltflib decodes it
(:mod:`scenes._gltf_schema`), and every index, length and value before it is used (the
container, buffers and URIs in :mod:`scenes._gltf_file`, the accessors and images in
:mod:`scenes._gltf_data`, the nodes in :mod:`scenes._gltf_nodes`); what cannot be read is
one :class:`~models.errors.UserError` line naming the file and why: a required extension
this reader does not decode (Draco, meshopt, KTX2 / Basis, WebP and any other not in
``scenes._gltf_file._EXTENSIONS``), or data that only such an extension holds.

KHR_texture_transform and the tangent frame: the map is sampled at ``uv' = A uv + offset``,
A = R S with R = [[cos, sin], [-sin, cos]], counter-clockwise in glTF's UV space (v down) as
the extension's text, the Khronos sample viewer, Blender and Babylon.js have it (the GLSL
listing in its README is the transpose, KhronosGroup/glTF#1563). The texels' x and y then
mean the surface directions in which u' and the image's up (-v') increase. With the file's
frame (T along +u, B = w N x T along -v) standing for the surface derivatives, those
directions are ``[T B] A_t^-1`` (A_t is A in (u, -v) coordinates): T' is its first column,
made unit, and the handedness becomes ``w sign(det A)``. This is exact for an offset or a
scale, mirroring included, on any mesh (the derivative directions do not change, a negative
scale reverses one), and for a rotation exact where the UV layout is locally conformal, as
the file's orthonormal frame assumes (elsewhere the rotated direction depends on the lengths
of dP/du and dP/dv, which a unit tangent does not carry). A mesh without tangents gets
MikkTSpace on ``uv'`` itself, the frame a baker of this texture placement uses; on a
conformal layout the two agree (the tests check it).
"""

import math
import warnings

import numpy as np

from .mesh import Mesh
from .mikktspace import mikktspace_tangents
from ._gltf_data import accessor, texture_image
from ._gltf_file import given, read_asset
from ._gltf_nodes import mesh_instances, singular
from ._gltf_schema import mesh_label

__all__ = ["load_gltf", "load_glb", "SceneWarning"]

_TRIANGLES = 4
_DRACO = "KHR_draco_mesh_compression"
#: A triangle has zero area where twice its area is at most this times its longest edge
#: squared (what float rounding leaves of an exactly flat one).
_FLAT = 1e-12


class SceneWarning(UserWarning):
    """Something a scene file lacks that was made up for it (tangents), or left out."""


def load_gltf(path):
    """The mesh of a glTF 2.0 file (``.glb`` or ``.gltf``), in world space.

    Raises
    ------
    models.errors.UserError
        The file cannot be read, is not glTF 2.0, needs what this reader does not decode,
        or its mesh lacks what a scene needs.

    Warns
    -----
    SceneWarning
        The mesh has no tangents (MikkTSpace tangents are made), or primitives are left out.
    """
    path = str(path)
    asset = read_asset(path)
    instances = mesh_instances(asset)
    if not instances:
        asset.fail("the scene has no mesh")
    prims, skipped = [], []
    for mesh_index, world, node_index in instances:
        mesh = asset.item("meshes", mesh_index, f"node {node_index}")
        label = mesh_label(mesh_index, mesh.name)
        for k, prim in enumerate(given(mesh.primitives, [])):
            what = f"{label} primitive {k}"
            if given(prim.mode, _TRIANGLES) != _TRIANGLES:
                skipped.append(f"{what} (not triangles)")
                continue
            texture = _normal_texture(asset, prim, what)
            if texture is None:
                skipped.append(f"{what} (no normal texture)")
                continue
            prims.append((what, prim, world, texture))
    if not prims:
        asset.fail("no triangle primitive has a material with a normal texture "
                   "(normalTexture)")
    counts = {}
    for _, _, _, texture in prims:
        key = (texture["index"], texture["scale"])
        counts[key] = counts.get(key, 0) + 1
    chosen = max(counts, key=counts.get)
    for what, _, _, texture in prims:
        if texture["index"] != chosen[0]:
            skipped.append(f"{what} (another normal texture)")
        elif texture["scale"] != chosen[1]:
            skipped.append(f"{what} (another normalTexture.scale)")
    prims = [p for p in prims if (p[3]["index"], p[3]["scale"]) == chosen]
    parts, flat = [], []
    for what, prim, world, texture in prims:
        part = _primitive(asset, what, prim, world, texture)
        (parts if part["area"] else flat).append((what, part))
    if not parts:
        asset.fail(f"no triangle is left to draw: every triangle of "
                   f"{', '.join(what for what, _ in flat)} has zero area")
    skipped += [f"{what} (every triangle has zero area)" for what, _ in flat]
    normal_map = texture_image(asset, chosen[0], "normal texture")
    merged = {key: [] for key in ("positions", "normals", "uvs", "tangents", "triangles")}
    missing_tangents, base = [], 0
    for what, part in parts:
        if part["tangents"] is None:
            missing_tangents.append(what)
            part["tangents"] = mikktspace_tangents(_within_one(part["positions"]),
                                                   part["normals"], part["uvs"],
                                                   part["triangles"])
        for key in ("positions", "normals", "uvs", "tangents"):
            merged[key].append(part[key])
        merged["triangles"].append(part["triangles"] + base)
        base += len(part["positions"])
    if skipped:
        warnings.warn(f"{path}: left out {', '.join(skipped)}", SceneWarning, stacklevel=2)
    if missing_tangents:
        warnings.warn(f"{path}: {', '.join(missing_tangents)} has no TANGENT attribute; "
                      f"using MikkTSpace tangents", SceneWarning, stacklevel=2)
    name = asset.item("meshes", instances[0][0], "the scene").name or "mesh"
    return Mesh(name=name, normal_map=normal_map, normal_scale=chosen[1],
                **{key: np.concatenate(value) for key, value in merged.items()})


#: The name it had before glTF files (.gltf) were read too.
load_glb = load_gltf


def _normal_texture(asset, prim, what):
    """The primitive's material's normal texture: its ``index``, ``scale``, ``texCoord``
    and UV transform ``matrix`` (2, 3) (KHR_texture_transform, or None); None where there
    is no material or it has no normal texture."""
    if prim.material is None:
        return None
    material = asset.item("materials", prim.material, what)
    where = f"material {prim.material}'s normalTexture"
    info = material.normalTexture
    if info is None:
        return None
    asset.item("textures", info.index, where)
    texture = {"index": info.index, "scale": float(given(info.scale, 1.0)),
               "texCoord": asset.at_least(given(info.texCoord, 0), 0, where, "texCoord"),
               "matrix": None}
    # pygltflib keeps an extension as its raw JSON object, its types checked.
    transform = asset.extensions(info).get("KHR_texture_transform")
    if transform is not None:
        where = f"{where} KHR_texture_transform"
        offset = [float(v) for v in given(transform.get("offset"), [0.0, 0.0])]
        angle = float(given(transform.get("rotation"), 0.0))
        scale = [float(v) for v in given(transform.get("scale"), [1.0, 1.0])]
        c, s = np.cos(angle), np.sin(angle)
        linear = np.array([[c, s], [-s, c]]) @ np.diag(scale)
        if singular(linear):
            asset.fail(f"{where} scale {scale} is singular")
        texture["matrix"] = np.concatenate([linear, np.array(offset)[:, None]], axis=1)
        texture["texCoord"] = asset.at_least(given(transform.get("texCoord"),
                                                   texture["texCoord"]), 0, where, "texCoord")
    return texture


def _primitive(asset, what, prim, world, texture):
    """One primitive in world space: positions, normals, uvs (transformed), tangents (or
    None), triangles, and ``area``: whether any triangle has a nonzero area."""
    attrs = _attributes(prim)
    uv_name = f"TEXCOORD_{texture['texCoord']}"
    needs = {"POSITION": "", "NORMAL": " (vertex normals are needed)",
             uv_name: " (the normal map needs UVs)"}
    for name, why in needs.items():
        if attrs.get(name) is None:
            asset.fail(f"{what} has no {name} attribute{why}")
    if _DRACO in asset.extensions(prim):
        used = [attrs[name] for name in (*needs, "TANGENT") if attrs.get(name) is not None]
        used += [prim.indices] if prim.indices is not None else []
        if any(asset.item("accessors", index, what).bufferView is None for index in used):
            asset.fail(f"{what} is compressed with {_DRACO}, which this reader does not "
                       f"decode")
    positions = _attribute(asset, what, attrs, "POSITION", "VEC3", stored=True)
    count = len(positions)
    normals = _attribute(asset, what, attrs, "NORMAL", "VEC3", count=count)
    uvs = _attribute(asset, what, attrs, uv_name, "VEC2", count=count)
    tangents = None
    if attrs.get("TANGENT") is not None:
        tangents = _attribute(asset, what, attrs, "TANGENT", "VEC4", count=count)
    if prim.indices is not None:
        indices = accessor(asset, prim.indices, f"{what} indices", "SCALAR", stored=True,
                           indices=True)[:, 0]
    else:
        indices = np.arange(count)
    if len(indices) % 3:
        asset.fail(f"{what} has {len(indices)} indices, not a positive multiple of 3")
    triangles = indices.astype(np.int64).reshape(-1, 3)
    if triangles.max() >= count:
        asset.fail(f"{what} indices must be below its {count} vertices")
    linear = world[:3, :3]
    with np.errstate(over="ignore"):
        world_positions = positions @ linear.T + world[:3, 3]
    _finite(asset, f"{what} POSITION in world space", world_positions)
    direction = _within_one(linear)                 # the same directions, and no overflow
    mirrored = np.linalg.det(direction) < 0
    if mirrored:
        triangles = triangles[:, ::-1].copy()       # a mirroring node flips the winding
    out_normals = _unit(normals @ np.linalg.inv(direction), f"{what} NORMAL", asset)
    if tangents is not None:
        xyz = tangents[:, :3] @ direction.T
        # Keep T in the plane of N (an unnormalized or skewed export).
        xyz -= out_normals * np.sum(xyz * out_normals, axis=1, keepdims=True)
        tangents = np.concatenate([_unit(xyz, f"{what} TANGENT", asset),
                                   np.where((tangents[:, 3:] < 0) != mirrored, -1.0, 1.0)],
                                  axis=1)
    if texture["matrix"] is not None:
        with np.errstate(over="ignore"):
            uvs = uvs @ texture["matrix"][:, :2].T + texture["matrix"][:, 2]
        _finite(asset, f"{what} {uv_name} through KHR_texture_transform", uvs)
        if tangents is not None:
            tangents = _transformed_frame(out_normals, tangents, texture["matrix"][:, :2])
    return {"positions": world_positions, "normals": out_normals, "uvs": uvs,
            "tangents": tangents, "triangles": triangles,
            "area": _any_area(world_positions, triangles)}


def _attributes(prim):
    """The primitive's attributes, name -> accessor index. pygltflib holds them as the
    attributes of an ``Attributes`` (the names it knows and any other, TEXCOORD_2 or
    _CUSTOM, alike), or as the JSON's empty dict where there are none."""
    attrs = prim.attributes
    return dict(attrs) if isinstance(attrs, dict) else vars(attrs)


def _attribute(asset, what, attrs, name, kind, **options):
    values = accessor(asset, attrs[name], f"{what} {name}", kind, **options)
    _finite(asset, f"{what} {name}", values)
    return values


def _finite(asset, what, values):
    bad = ~np.isfinite(values).all(axis=1)
    if bad.any():
        asset.fail(f"{what} has a non-finite value at vertex {int(np.argmax(bad))}")


def _transformed_frame(normals, tangents, linear):
    """The tangent frame that a normal map sampled at ``linear @ uv`` means (see the module
    docstring): T' = p T + q B, made unit, with the first column (p, q) of A_t^-1, and the
    handedness times sign(det A)."""
    linear = _within_one(linear)                    # (p, q)'s direction is what counts
    inverse = np.linalg.inv(linear)
    p, q = inverse[0, 0], -inverse[1, 0]
    t, w = tangents[:, :3], tangents[:, 3:]
    b = w * np.cross(normals, t)
    turned = p * t + q * b
    turned /= np.linalg.norm(turned, axis=1, keepdims=True)
    return np.concatenate([turned, w * np.sign(np.linalg.det(linear))], axis=1)


def _within_one(values):
    """``values`` scaled by a power of two to below 1 in size: every direction, angle and
    equality as it was (the scaling is exact), and no square or product overflows."""
    top = float(np.abs(values).max())
    return np.ldexp(values, -math.frexp(top)[1]) if top > 0 else values


def _any_area(positions, triangles):
    scaled = _within_one(positions)
    a, b, c = (scaled[triangles[:, k]] for k in range(3))
    twice = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    longest = np.max([np.sum((b - a) ** 2, axis=1), np.sum((c - b) ** 2, axis=1),
                      np.sum((a - c) ** 2, axis=1)], axis=0)
    return bool((twice > _FLAT * longest).any())


def _unit(v, what, asset):
    length = np.linalg.norm(v, axis=1, keepdims=True)
    if not (length > 0).all():
        asset.fail(f"{what} has a zero vector at vertex {int(np.argmin(length))}")
    return v / length
