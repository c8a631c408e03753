"""Pictures as PNG files, and the heat map of an error."""

import io

import numpy as np
from PIL import Image

__all__ = ["png_bytes", "heat_map", "HEAT_LIMIT"]

#: The difference (8-bit levels) that the heat map shows as white; black is none.
HEAT_LIMIT = 8


def png_bytes(image):
    """A (h, w) or (h, w, 3) uint8 picture as the bytes of a PNG file."""
    out = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image)).save(out, format="PNG")
    return out.getvalue()


def heat_map(got, reference, covered):
    """RGB (h, w, 3) uint8: per covered pixel |got - reference| in levels on a black-red-
    yellow-white ramp up to :data:`HEAT_LIMIT` (white at the limit and above); pixels no
    triangle covers are dark blue.

    Parameters
    ----------
    got, reference : (h, w) uint8
    covered : (h, w) bool
    """
    diff = np.abs(got.astype(np.int64) - reference.astype(np.int64))
    t = np.minimum(diff / HEAT_LIMIT, 1.0)
    rgb = np.stack([np.clip(3 * t, 0, 1), np.clip(3 * t - 1, 0, 1), np.clip(3 * t - 2, 0, 1)],
                   axis=-1)
    out = np.rint(rgb * 255).astype(np.uint8)
    out[~covered] = (0, 0, 48)
    return out
