"""A triangle rasterizer in NumPy: which triangle covers each pixel centre, and where.

Every triangle's rows are cut by its three edges into spans of candidate pixels, all at once
(chunks of triangles bound the memory), each tested against the three edge functions (either
winding: a mesh is seen from both sides), and the nearest candidate
of each pixel wins. The caller interpolates: the barycentric coordinates returned are those
of the screen (affine); a perspective view divides them by each vertex's w itself.
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["Fragments", "rasterize"]

#: Pixel rows per chunk of triangles (bounds the candidates tested at once).
CHUNK_ROWS = 1 << 16


@dataclass(frozen=True)
class Fragments:
    """The covered pixels of a ``width`` x ``height`` raster.

    Attributes
    ----------
    pixels : (k,) int64, ``row * width + column``, increasing
    triangles : (k,) int64, the triangle seen at each
    bary : (k, 3) float64, its screen-space barycentric coordinates (sum 1)
    """

    width: int
    height: int
    pixels: np.ndarray
    triangles: np.ndarray
    bary: np.ndarray


def rasterize(xy, depth, triangles, width, height):
    """Rasterize triangles given in pixel units (x right, y down; pixel (c, r) has its centre
    at (c + 0.5, r + 0.5)).

    Parameters
    ----------
    xy : (v, 2) float64
    depth : (v,) float64, smaller is nearer (interpolated linearly on the screen); ties go to
        the triangle listed first
    triangles : (f, 3) int64
    width, height : int

    Returns
    -------
    Fragments
    """
    xy = np.asarray(xy, dtype=np.float64)
    depth = np.asarray(depth, dtype=np.float64)
    triangles = np.asarray(triangles, dtype=np.int64)
    p = xy[triangles]                                           # (f, 3, 2)
    lo = np.maximum(np.ceil(p.min(axis=1) - 0.5).astype(np.int64), 0)
    hi = np.minimum(np.floor(p.max(axis=1) - 0.5).astype(np.int64), [width - 1, height - 1])
    rows = np.maximum(hi[:, 1] - lo[:, 1] + 1, 0) * (hi[:, 0] >= lo[:, 0])
    area = ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
            - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))
    keep = np.flatnonzero((rows > 0) & (area != 0))
    best_depth = np.full(width * height, np.inf)
    best_tri = np.full(width * height, -1, dtype=np.int64)
    best_bary = np.zeros((width * height, 3))
    bounds = np.cumsum(rows[keep])
    start = 0
    while start < len(keep):
        stop = int(np.searchsorted(bounds, (bounds[start - 1] if start else 0)
                                   + CHUNK_ROWS, side="right"))
        stop = max(stop, start + 1)
        _chunk(keep[start:stop], p, depth, triangles, area, lo, hi, rows, width,
               best_depth, best_tri, best_bary)
        start = stop
    pixels = np.flatnonzero(best_tri >= 0)
    return Fragments(width=width, height=height, pixels=pixels, triangles=best_tri[pixels],
                     bary=best_bary[pixels])


def _spans(tri, py, p, area, lo, hi):
    """The columns of row ``py`` that triangle ``tri`` may cover: the row's centre line cut
    by the three edges' half-planes, one pixel wider each side (the exact test follows)."""
    cy = py + 0.5
    sign = np.sign(area[tri])
    left = np.full(len(tri), -np.inf)
    right = np.full(len(tri), np.inf)
    empty = np.zeros(len(tri), dtype=bool)
    q = p[tri]
    for i in range(3):
        a, b = q[:, (i + 1) % 3], q[:, (i + 2) % 3]
        # sign * E(x) = k x + c >= 0 on the inside of edge a -> b.
        k = -(b[:, 1] - a[:, 1]) * sign
        c = ((b[:, 0] - a[:, 0]) * (cy - a[:, 1]) + (b[:, 1] - a[:, 1]) * a[:, 0]) * sign
        with np.errstate(divide="ignore", invalid="ignore"):
            x = -c / k
        left = np.where(k > 0, np.maximum(left, x), left)
        right = np.where(k < 0, np.minimum(right, x), right)
        empty |= (k == 0) & (c < 0)
    first = np.maximum(np.ceil(np.maximum(left, -1e9) - 0.5).astype(np.int64) - 1, lo[tri, 0])
    last = np.minimum(np.floor(np.minimum(right, 1e9) - 0.5).astype(np.int64) + 1, hi[tri, 0])
    count = np.where(empty, 0, np.maximum(last - first + 1, 0))
    return first, count


def _chunk(tris, p, depth, triangles, area, lo, hi, rows, width, best_depth, best_tri,
           best_bary):
    r = rows[tris]
    tri = np.repeat(tris, r)
    py = lo[tri, 1] + np.arange(int(r.sum())) - np.repeat(np.cumsum(r) - r, r)
    first, n = _spans(tri, py, p, area, lo, hi)
    tri, py, first = np.repeat(tri, n), np.repeat(py, n), np.repeat(first, n)
    px = first + np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)
    cx, cy = px + 0.5, py + 0.5
    q = p[tri]
    inv = 1.0 / area[tri]
    # Barycentric coordinate of vertex i: the edge function of the opposite edge over the area.
    b0 = ((q[:, 2, 0] - q[:, 1, 0]) * (cy - q[:, 1, 1])
          - (q[:, 2, 1] - q[:, 1, 1]) * (cx - q[:, 1, 0])) * inv
    b1 = ((q[:, 0, 0] - q[:, 2, 0]) * (cy - q[:, 2, 1])
          - (q[:, 0, 1] - q[:, 2, 1]) * (cx - q[:, 2, 0])) * inv
    b2 = 1.0 - b0 - b1
    inside = (b0 >= 0) & (b1 >= 0) & (b2 >= 0)
    tri, px, py, b0, b1, b2 = (x[inside] for x in (tri, px, py, b0, b1, b2))
    d = depth[triangles[tri]]
    z = b0 * d[:, 0] + b1 * d[:, 1] + b2 * d[:, 2]
    pix = py * width + px
    # A pixel with one candidate takes it; among several, the nearest, then the first listed.
    shared = np.bincount(pix, minlength=len(best_depth))[pix] > 1
    win = np.flatnonzero(~shared)
    if shared.any():
        many = np.flatnonzero(shared)
        many = many[np.lexsort((tri[many], z[many], pix[many]))]
        head = np.ones(len(many), dtype=bool)
        head[1:] = pix[many[1:]] != pix[many[:-1]]
        win = np.concatenate([win, many[head]])
    pix = pix[win]
    nearer = z[win] < best_depth[pix]
    win, pix = win[nearer], pix[nearer]
    best_depth[pix] = z[win]
    best_tri[pix] = tri[win]
    best_bary[pix] = np.stack([b0[win], b1[win], b2[win]], axis=1)
