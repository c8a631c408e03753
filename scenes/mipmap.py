"""Mipmapped lookups: what a renderer samples, and what that does to a converted map.

A renderer reads a minified texture from its mip chain (trilinear filtering: bilinear in the
two levels nearest the pixel's level of detail, blended), and each level averages 2 x 2
texels of the one below. The mips of a map converted to the unit's frame average texels
converted with different frames where the frame turns (a UV island's seams, the rim tops'
half-turn), while the asset's own map averages texels of one smooth frame.
:func:`trilinear_normals` samples the chain of any map (the asset's, or a converted one) at
each pixel's level of detail, from the exact screen-space derivatives of its UV
(:func:`scenes.cotangent.screen_derivatives`).
"""

import numpy as np

from .cotangent import screen_derivatives
from .mesh import decode_normal_map
from .texture import sample_bilinear

__all__ = ["mip_chain", "level_of_detail", "trilinear_normals"]


def mip_chain(texels):
    """The levels of ``texels`` (h, w, c): level 0 as float64, then each the 2 x 2 box
    average of the one before (an odd side keeps its last row or column), down to 1 x 1."""
    levels = [np.asarray(texels, dtype=np.float64)]
    while max(levels[-1].shape[:2]) > 1:
        t = levels[-1]
        h, w = t.shape[:2]
        t = t[:h - (h % 2) if h > 1 else h, :w - (w % 2) if w > 1 else w]
        if t.shape[0] > 1:
            t = 0.5 * (t[0::2] + t[1::2])
        if t.shape[1] > 1:
            t = 0.5 * (t[:, 0::2] + t[:, 1::2])
        levels.append(t)
    return levels


def level_of_detail(scene, streams, size):
    """(k,) the level of detail of each pixel for a texture of ``size`` (h, w): log2 of the
    longer of the UV's screen derivatives in texels (OpenGL's rho), at least 0."""
    _, _, duv_dx, duv_dy = screen_derivatives(scene, streams)
    scale = np.array([size[1], size[0]], dtype=np.float64)
    rho = np.maximum(np.linalg.norm(duv_dx * scale, axis=1),
                     np.linalg.norm(duv_dy * scale, axis=1))
    return np.maximum(np.log2(np.maximum(rho, 1e-300)), 0.0)


def trilinear_normals(scene, streams, texels, *, scale=1.0):
    """(k, 3) unit normals of the map ``texels`` at each pixel, sampled trilinearly from its
    mip chain at the pixel's level of detail, then decoded (glTF's way)."""
    levels = mip_chain(texels)
    lod = np.minimum(level_of_detail(scene, streams, texels.shape[:2]), len(levels) - 1)
    low = np.floor(lod).astype(np.int64)
    high = np.minimum(low + 1, len(levels) - 1)
    blend = (lod - low)[:, None]
    # Each pixel blends its two levels (one where both are the last).
    value = np.zeros((len(lod), texels.shape[2]))
    for k in np.unique(np.concatenate([low, high])):
        pick = (low == k) | (high == k)
        sample = sample_bilinear(levels[k], streams.uv[pick])
        weight = np.where(low[pick] == k, 1.0 - blend[pick, 0], 0.0) \
            + np.where(high[pick] == k, blend[pick, 0], 0.0)
        weight = np.where((low[pick] == k) & (high[pick] == k), 1.0, weight)
        value[pick] += weight[:, None] * sample
    return decode_normal_map(value, scale)
