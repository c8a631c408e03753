"""Normal maps in the unit's frame.

The unit brings L and V into the implicit frame of N alone, T = normalize(Y x N) =
(Nz, 0, -Nx) R, B = N x T (shared/SPEC.md section 3), not the MikkTSpace frame the asset's
map was baked in. :func:`convert_normal_map` re-bakes the map: it rasterizes the mesh in UV
space and, per texel, rotates the decoded normal out of the interpolated MikkTSpace frame
(T, B = w N x T, N) into the unit's frame of the same interpolated N, re-encodes it, and pads
the borders of the UV islands so that bilinear lookups near an island's edge read converted
texels.
"""

from dataclasses import dataclass

import numpy as np

from .mesh import decode_normal_map, encode_normal_map
from .raster import rasterize

__all__ = ["ConvertedMap", "convert_normal_map", "unit_frame", "PAD_TEXELS"]

#: Rings of texels added around every UV island (a bilinear lookup reaches one texel out).
PAD_TEXELS = 4


@dataclass(frozen=True)
class ConvertedMap:
    """Attributes
    ----------
    texels : (h, w, 3) uint8, the map in the unit's frame (scale already applied)
    covered : (h, w) bool, texels whose centre lies on the mesh (the rest is padding, or
        the flat normal where no island is near)
    """

    texels: np.ndarray
    covered: np.ndarray


def unit_frame(n):
    """The unit's T and B for unit normals ``n`` (k, 3): the implicit frame, and where
    1 - Ny^2 is 0 (the pole) its limit with azimuth 0, T = (1, 0, 0) (what the ``axis`` pole
    policy outputs)."""
    nx, ny, nz = n[:, 0], n[:, 1], n[:, 2]
    h = nx * nx + nz * nz
    pole = h <= 0.0
    r = 1.0 / np.sqrt(np.where(pole, 1.0, h))
    t = np.stack([nz * r, np.zeros(len(n)), -nx * r], axis=1)
    b = np.stack([-nx * ny * r, h * r, -ny * nz * r], axis=1)       # N x T
    t[pole] = [1.0, 0.0, 0.0]
    b[pole] = np.cross(n[pole], t[pole])
    return t, b


def to_unit_frame(vectors, n):
    """World vectors (k, 3) in the unit's frame of ``n``."""
    t, b = unit_frame(n)
    return np.stack([np.sum(vectors * t, 1), np.sum(vectors * b, 1), np.sum(vectors * n, 1)],
                    axis=1)


def convert_normal_map(mesh, *, pad=PAD_TEXELS):
    """The mesh's normal map rotated, texel by texel, into the unit's frame.

    Where UV islands overlap, a texel takes the frame of the triangle listed first. A
    triangle is moved by whole UV tiles so that its lowest corner lies in the texture; the
    part of it beyond the texture's far edge is not converted (padding fills it).

    Returns
    -------
    ConvertedMap
    """
    h, w = mesh.normal_map.shape[:2]
    corner = mesh.triangles.reshape(-1)
    uv = mesh.uvs[corner].reshape(-1, 3, 2)
    uv = (uv - np.floor(uv.min(axis=1, keepdims=True))).reshape(-1, 2)
    tris = np.arange(len(corner)).reshape(-1, 3)
    frags = rasterize(uv * [w, h], np.zeros(len(uv)), tris, w, h)
    ids = tris[frags.triangles]                        # (k, 3) into the corner arrays
    b = frags.bary

    def lerp(attr):
        return np.einsum("kc,kcd->kd", b, attr[corner][ids])

    n = lerp(mesh.normals)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    t = lerp(mesh.tangents[:, :3])
    t -= n * np.sum(t * n, axis=1, keepdims=True)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    handed = np.where(lerp(mesh.tangents[:, 3:]) < 0, -1.0, 1.0)
    bt = handed * np.cross(n, t)
    m = decode_normal_map(mesh.normal_map.reshape(-1, 3)[frags.pixels], mesh.normal_scale)
    world = m[:, 0:1] * t + m[:, 1:2] * bt + m[:, 2:3] * n
    vectors = np.zeros((h * w, 3))
    vectors[:, 2] = 1.0
    vectors[frags.pixels] = to_unit_frame(world, n)
    covered = np.zeros(h * w, dtype=bool)
    covered[frags.pixels] = True
    filled = _pad(vectors.reshape(h, w, 3), covered.reshape(h, w), pad)
    return ConvertedMap(texels=encode_normal_map(filled), covered=covered.reshape(h, w))


def _pad(vectors, covered, rings):
    """Each of ``rings`` times, every texel next to a filled one takes the normalized mean of
    its filled neighbours (8-connected, wrapping as the sampler does)."""
    h, w = covered.shape
    vectors = vectors.reshape(h * w, 3).copy()
    filled = covered.reshape(-1).copy()
    offsets = [(dy, dx) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dy or dx]
    for _ in range(rings):
        grid = filled.reshape(h, w)
        near = np.zeros((h, w), dtype=bool)
        for dy, dx in offsets:
            near |= np.roll(grid, (dy, dx), axis=(0, 1))
        front = np.flatnonzero(near.reshape(-1) & ~filled)
        if len(front) == 0:
            break
        y, x = np.divmod(front, w)
        total = np.zeros((len(front), 3))
        for dy, dx in offsets:
            source = ((y - dy) % h) * w + (x - dx) % w
            total += vectors[source] * filled[source][:, None]
        vectors[front] = total / np.linalg.norm(total, axis=1, keepdims=True)
        filled[front] = True
    return vectors.reshape(h, w, 3)
