"""The built-in procedural meshes, each with a normal map of its own: a sphere (every normal
direction, both poles), a y-up floor (its normal exactly on the paper's pole) and a torus
lying in the xz plane (normals through every elevation, a ring of them at each pole).

Their tangents are the MikkTSpace port's (:mod:`scenes.mikktspace`), as a baker would make
them. The normal maps come from height fields: bumps, rivets and grooves on a flat ground,
so part of every map is flat ((0, 0, 1): no detail to light).
"""

import numpy as np

from .mesh import Mesh, encode_normal_map
from .mikktspace import mikktspace_tangents

__all__ = ["sphere_mesh", "floor_mesh", "torus_mesh", "height_normal_map"]

#: Size of the procedural normal maps, texels.
MAP_SIZE = 512


def height_normal_map(height, strength):
    """A tangent-space normal map (glTF's convention: +x along +u, +y up the image) from a
    periodic height field (h, w) in texels, as uint8 texels."""
    dh_du = (np.roll(height, -1, axis=1) - np.roll(height, 1, axis=1)) * 0.5
    dh_dv = (np.roll(height, -1, axis=0) - np.roll(height, 1, axis=0)) * 0.5
    # Up the image is -v, so the surface's slope along +y is -dh/dv.
    n = np.stack([-strength * dh_du, strength * dh_dv, np.ones_like(height)], axis=-1)
    return encode_normal_map(n / np.linalg.norm(n, axis=-1, keepdims=True))


def _pattern(size, cells_u, cells_v):
    """Round bumps on a grid of cells, flat ground between them, and a groove along u."""
    u = (np.arange(size) + 0.5) / size
    uu, vv = np.meshgrid(u * cells_u, u * cells_v)
    fu, fv = uu % 1.0 - 0.5, vv % 1.0 - 0.5
    r2 = (fu * fu + fv * fv) / 0.09
    bumps = np.where(r2 < 1.0, np.sqrt(np.maximum(1.0 - r2, 0.0)), 0.0) * 6.0
    groove = np.exp(-((u[:, None] * cells_v * 2 % 1.0 - 0.5) ** 2) / 0.002) * 2.0
    return bumps - groove * np.ones((1, size))


def _mesh(name, positions, normals, uvs, triangles, normal_map):
    tangents = mikktspace_tangents(positions, normals, uvs, triangles)
    return Mesh(name=name, positions=positions, normals=normals, uvs=uvs, tangents=tangents,
                triangles=triangles, normal_map=normal_map)


def _grid(columns, rows):
    """Two triangles per cell of a (rows + 1) x (columns + 1) vertex grid (:func:`_facing`
    turns them to face the normals)."""
    k = np.arange(rows)[:, None] * (columns + 1) + np.arange(columns)[None, :]
    a, b, c, d = k, k + 1, k + columns + 1, k + columns + 2
    return np.concatenate([np.stack([a, c, b], -1).reshape(-1, 3),
                           np.stack([b, c, d], -1).reshape(-1, 3)]).astype(np.int64)


def _facing(positions, normals, triangles):
    """``triangles`` with each one's winding turned to face its vertex normals."""
    p = positions[triangles]
    face = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    flip = np.sum(face * normals[triangles].sum(axis=1), axis=1) < 0
    out = triangles.copy()
    out[flip] = out[flip][:, ::-1]
    return out


def sphere_mesh(*, columns=96, rows=48):
    """A unit sphere; v = 0 at the north pole (+y)."""
    u = np.linspace(0.0, 1.0, columns + 1)
    v = np.linspace(0.0, 1.0, rows + 1)
    uu, vv = np.meshgrid(u, v)
    theta, phi = uu * 2 * np.pi, vv * np.pi
    normals = np.stack([np.sin(phi) * np.sin(theta), np.cos(phi), np.sin(phi) * np.cos(theta)],
                       axis=-1).reshape(-1, 3)
    normals[:columns + 1] = [0.0, 1.0, 0.0]         # the poles exactly (sin(pi) is not 0)
    normals[-(columns + 1):] = [0.0, -1.0, 0.0]
    positions = normals.copy()
    uvs = np.stack([uu, vv], axis=-1).reshape(-1, 2)
    tris = _grid(columns, rows)
    p = positions[tris]
    keep = ~((p[:, 0] == p[:, 1]).all(1) | (p[:, 0] == p[:, 2]).all(1)
             | (p[:, 1] == p[:, 2]).all(1))
    tris = _facing(positions, normals, tris[keep])
    return _mesh("sphere", positions, normals, uvs, tris, height_normal_map(
        _pattern(MAP_SIZE, 12, 6), 0.35))


def floor_mesh(*, size=4.0, cells=8):
    """A square floor in the plane y = 0, normals exactly (0, 1, 0)."""
    t = np.linspace(0.0, 1.0, cells + 1)
    uu, vv = np.meshgrid(t, t)
    positions = np.stack([(uu - 0.5) * size, np.zeros_like(uu), (vv - 0.5) * size],
                         axis=-1).reshape(-1, 3)
    normals = np.tile([0.0, 1.0, 0.0], (len(positions), 1))
    uvs = np.stack([uu, vv], axis=-1).reshape(-1, 2)
    tris = _facing(positions, normals, _grid(cells, cells))
    return _mesh("floor", positions, normals, uvs, tris, height_normal_map(
        _pattern(MAP_SIZE, 8, 8), 0.35))


def torus_mesh(*, major=1.0, minor=0.4, columns=96, rows=40):
    """A torus around the y axis."""
    u = np.linspace(0.0, 1.0, columns + 1)
    v = np.linspace(0.0, 1.0, rows + 1)
    uu, vv = np.meshgrid(u, v)
    theta, phi = uu * 2 * np.pi, vv * 2 * np.pi
    normals = np.stack([np.cos(phi) * np.sin(theta), np.sin(phi), np.cos(phi) * np.cos(theta)],
                       axis=-1).reshape(-1, 3)
    ring = np.stack([np.sin(theta), np.zeros_like(theta), np.cos(theta)], axis=-1).reshape(-1, 3)
    positions = ring * major + normals * minor
    uvs = np.stack([uu, vv], axis=-1).reshape(-1, 2)
    tris = _facing(positions, normals, _grid(columns, rows))
    return _mesh("torus", positions, normals, uvs, tris, height_normal_map(
        _pattern(MAP_SIZE, 16, 6), 0.35))
