"""The per-pixel frame work of each way of lighting a normal map, and what each stores per
vertex (the table is :mod:`scenes.cost`'s).

The per-pixel frame work of the classic path and of the asset's frame is written here as
the code the scenes run (:func:`classic_pixel_frame`, used by :mod:`scenes.streams`;
:func:`asset_pixel_frame`, used by :mod:`scenes.frames`), so that :data:`PIXEL_OPS` can be
checked against an instrumented run (tests/scenes/test_frame_cost.py). A reciprocal square
root counts once (``square_roots``), as a GPU's ``inversesqrt``.
"""

import numpy as np

__all__ = ["classic_pixel_frame", "asset_pixel_frame", "PIXEL_OPS", "STORED", "INTERPOLATED"]



def _dot(a, b):
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def classic_pixel_frame(n, t, w):
    """The classic path's frame at a pixel: the interpolated tangent ``t`` (k, 3) made
    orthogonal to the unit normal ``n`` and normalized, and B = w (N x T) (``w`` (k,) the
    interpolated handedness, its sign taken).

    Returns
    -------
    t, b : (k, 3) float64
    """
    t = t - n * _dot(t, n)[:, None]
    t = t * np.power(_dot(t, t), -0.5)[:, None]
    b = np.stack([n[:, 1] * t[:, 2] - n[:, 2] * t[:, 1], n[:, 2] * t[:, 0] - n[:, 0] * t[:, 2],
                  n[:, 0] * t[:, 1] - n[:, 1] * t[:, 0]], axis=1)
    return t, np.where((w < 0)[:, None], np.negative(b), b)


def asset_pixel_frame(cs):
    """The asset frame's interpolated (c, s) (k, 2) renormalized to unit length."""
    return cs * np.power(np.maximum(cs[:, 0] * cs[:, 0] + cs[:, 1] * cs[:, 1], 1e-300),
                         -0.5)[:, None]


#: Operations per pixel of each way's frame (once per pixel, whatever the number of vectors).
PIXEL_OPS = {
    "classic": {"multiplications": 18, "additions": 10, "square_roots": 1},
    "converted map": {"multiplications": 0, "additions": 0, "square_roots": 0},
    "asset frame": {"multiplications": 4, "additions": 1, "square_roots": 1},
}
#: Values stored per vertex beside its position, normal and UV.
STORED = {"classic": "T (3) and the handedness w",
          "converted map": "nothing (the map is re-baked in the unit's frame)",
          "asset frame": "c, s (2) and w; a vertex of triangles of different axes once per "
                         "axis",
          "cotangent": "nothing"}
#: Values interpolated per pixel beside N.
INTERPOLATED = {"classic": 4, "converted map": 0, "asset frame": 3, "cotangent": 0}
