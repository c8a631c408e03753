"""Normal maps in the unit's frame.

The unit brings L and V into the implicit frame of N alone, T = normalize(Y x N) =
(Nz, 0, -Nx) R, B = N x T (shared/SPEC.md section 3), or with another reference axis E
(``Config.axis``, :mod:`models.axes`) T = normalize(E x N), not the MikkTSpace frame the
asset's map was baked in; the map is converted for one axis. :func:`convert_normal_map`
re-bakes the map: it rasterizes the mesh in UV space and, per texel, rotates the decoded
normal out of the interpolated MikkTSpace frame (T, B = w N x T, N) into the unit's frame of
the same interpolated N, re-encodes it, and pads the borders of the UV islands so that
bilinear lookups near an island's edge read converted texels.
"""

from dataclasses import dataclass

import numpy as np

from tangent_unit.models.axes import from_unit_axes, to_unit_axes
from .mesh import decode_normal_map, encode_normal_map
from .raster import rasterize

__all__ = ["ConvertedMap", "convert_normal_map", "unit_frame", "PAD_TEXELS"]

#: Rings of texels added around every UV island (a bilinear lookup reaches one texel out).
PAD_TEXELS = 4

#: Texels converted at once: the per-texel arrays of a chunk stay in the processor's cache.
CHUNK_TEXELS = 1 << 14


@dataclass(frozen=True)
class ConvertedMap:
    """Attributes
    ----------
    texels : (h, w, 3) uint8, the map in the unit's frame (scale already applied)
    covered : (h, w) bool, texels whose centre lies on the mesh (the rest is padding, or
        the flat normal where no island is near)
    axis : str, the reference axis whose frame the texels are in
    """

    texels: np.ndarray
    covered: np.ndarray
    axis: str = "y"


def unit_frame(n, axis="y"):
    """The unit's T and B for unit normals ``n`` (k, 3) and reference ``axis``: the implicit
    frame, and where 1 - Ny^2 is 0 (the pole) its limit with azimuth 0, T = (1, 0, 0) in the
    unit's order (what the ``axis`` pole policy outputs). World vectors."""
    if axis != "y":
        t, b = unit_frame(to_unit_axes(n, axis))
        return from_unit_axes(t, axis), from_unit_axes(b, axis)
    nx, ny, nz = n[:, 0], n[:, 1], n[:, 2]
    h = nx * nx + nz * nz
    pole = h <= 0.0
    r = 1.0 / np.sqrt(np.where(pole, 1.0, h))
    t = np.stack([nz * r, np.zeros(len(n)), -nx * r], axis=1)
    b = np.stack([-nx * ny * r, h * r, -ny * nz * r], axis=1)       # N x T
    t[pole] = [1.0, 0.0, 0.0]
    b[pole] = np.cross(n[pole], t[pole])
    return t, b


def to_unit_frame(vectors, n, axis="y"):
    """World vectors (k, 3) in the unit's frame of ``n`` for reference ``axis``."""
    t, b = unit_frame(n, axis)
    return np.stack([np.sum(vectors * t, 1), np.sum(vectors * b, 1), np.sum(vectors * n, 1)],
                    axis=1)


def convert_normal_map(mesh, *, axis="y", pad=PAD_TEXELS):
    """The mesh's normal map rotated, texel by texel, into the unit's frame for reference
    ``axis``.

    A texel on the mesh is converted with the frame interpolated at its centre. A texel
    within ``pad`` rings of a UV island (the baker's padding, which a bilinear lookup near the
    island's edge reads) is converted with the frame of a neighbouring island triangle carried
    linearly out to its centre, so the padding stays the asset's own padding, in the unit's
    frame. Farther texels hold the flat normal (0, 0, 1).

    Where UV islands overlap, a texel takes the frame of the triangle listed first. A
    triangle is moved by whole UV tiles so that its lowest corner lies in the texture; the
    part of it beyond the texture's far edge is not covered (the padding reaches into it).

    Returns
    -------
    ConvertedMap
    """
    h, w = mesh.normal_map.shape[:2]
    corner = mesh.triangles.reshape(-1)
    uv = mesh.uvs[corner].reshape(-1, 3, 2)
    uv = uv - np.floor(uv.min(axis=1, keepdims=True))
    tris = np.arange(len(corner)).reshape(-1, 3)
    frags = rasterize(uv.reshape(-1, 2) * [w, h], np.zeros(len(corner)), tris, w, h)
    owner = np.full(h * w, -1, dtype=np.int64)
    owner[frags.pixels] = frags.triangles
    covered = owner >= 0
    owner = _pad(owner.reshape(h, w), pad).reshape(-1)
    texels = np.flatnonzero(owner >= 0)
    # Normal, tangent and handedness of every corner, gathered once per chunk of texels.
    corners = np.concatenate([mesh.normals, mesh.tangents], axis=1)[corner]
    stored = mesh.normal_map.reshape(-1, 3)
    out = np.zeros((h * w, 3), dtype=np.uint8)
    out[:] = encode_normal_map(np.array([0.0, 0.0, 1.0]))
    for start in range(0, len(texels), CHUNK_TEXELS):
        part = texels[start:start + CHUNK_TEXELS]
        tri = owner[part]
        y, x = np.divmod(part, w)
        centre = np.stack([(x + 0.5) / w, (y + 0.5) / h], axis=1)
        b = _barycentric(centre, uv[tri])
        attr = np.einsum("kc,kcd->kd", b, corners[tris[tri]])
        n = attr[:, 0:3]
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        t = attr[:, 3:6]
        t -= n * np.sum(t * n, axis=1, keepdims=True)
        t /= np.linalg.norm(t, axis=1, keepdims=True)
        handed = np.where(attr[:, 6:7] < 0, -1.0, 1.0)
        bt = handed * np.cross(n, t)
        m = decode_normal_map(stored[part], mesh.normal_scale)
        world = m[:, 0:1] * t + m[:, 1:2] * bt + m[:, 2:3] * n
        out[part] = encode_normal_map(to_unit_frame(world, n, axis))
    return ConvertedMap(texels=out.reshape(h, w, 3), covered=covered.reshape(h, w), axis=axis)


def _barycentric(points, corners):
    """Barycentric coordinates (k, 3) of ``points`` (k, 2) in triangles ``corners`` (k, 3, 2),
    outside the triangle too (then some are negative)."""
    a, b, c = corners[:, 0], corners[:, 1], corners[:, 2]
    e1, e2, d = b - a, c - a, points - a
    det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    s = (d[:, 0] * e2[:, 1] - d[:, 1] * e2[:, 0]) / det
    t = (e1[:, 0] * d[:, 1] - e1[:, 1] * d[:, 0]) / det
    return np.stack([1.0 - s - t, s, t], axis=1)


def _pad(owner, rings):
    """Each of ``rings`` times, every texel without a triangle next to one with a triangle
    takes that neighbour's (the first in a fixed order of the 8 neighbours; wrapping as the
    sampler does)."""
    h, w = owner.shape
    owner = owner.reshape(-1).copy()
    offsets = [(0, -1), (0, 1), (-1, 0), (1, 0), (-1, -1), (-1, 1), (1, -1), (1, 1)]
    for _ in range(rings):
        grid = (owner >= 0).reshape(h, w)
        near = np.zeros((h, w), dtype=bool)
        for dy, dx in offsets:
            near |= np.roll(grid, (dy, dx), axis=(0, 1))
        front = np.flatnonzero(near.reshape(-1) & (owner < 0))
        if len(front) == 0:
            break
        y, x = np.divmod(front, w)
        taken = np.full(len(front), -1, dtype=np.int64)
        for dy, dx in offsets:
            source = owner[((y + dy) % h) * w + (x + dx) % w]
            taken = np.where(taken < 0, source, taken)
        owner[front] = taken
    return owner.reshape(h, w)
