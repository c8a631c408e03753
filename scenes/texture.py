"""Texture lookups: bilinear, wrapping (glTF's default sampler, REPEAT)."""

import numpy as np

__all__ = ["sample_bilinear"]


def sample_bilinear(texture, uv):
    """The texture at ``uv`` (glTF's: v = 0 is the top row), bilinear between texel centres.

    Parameters
    ----------
    texture : (h, w, c) array
    uv : (k, 2) float64

    Returns
    -------
    (k, c) float64
    """
    h, w = texture.shape[:2]
    x = uv[:, 0] * w - 0.5
    y = uv[:, 1] * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    x0 = x0.astype(np.int64) % w
    y0 = y0.astype(np.int64) % h
    x1, y1 = (x0 + 1) % w, (y0 + 1) % h
    flat = texture.reshape(h * w, -1)
    top = flat[y0 * w + x0] * (1 - fx) + flat[y0 * w + x1] * fx
    bottom = flat[y1 * w + x0] * (1 - fx) + flat[y1 * w + x1] * fx
    return top * (1 - fy) + bottom * fy
