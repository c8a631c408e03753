"""A triangle mesh with a normal map: what a scene lights.

glTF's conventions throughout: UV (0, 0) is the top-left corner of the texture, so a UV's v
is the image row (down); the tangent's w is the handedness, B = w (N x T); a normal-map texel
decodes to ``2 c / 255 - 1`` and means ``x T + y B + z N``.
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["Mesh", "decode_normal_map", "encode_normal_map"]


@dataclass(frozen=True)
class Mesh:
    """Attributes
    ----------
    name : str
    positions, normals : (v, 3) float64 (world space; normals unit length)
    uvs : (v, 2) float64
    tangents : (v, 4) float64, xyz unit length and orthogonal to the normal, w = +-1
    triangles : (f, 3) int64, vertex indices, counter-clockwise seen from the front
    normal_map : (h, w, 3) uint8, the tangent-space normal texture as stored
    normal_scale : float, glTF's ``normalTexture.scale`` (multiplies the decoded x and y)
    """

    name: str
    positions: np.ndarray
    normals: np.ndarray
    uvs: np.ndarray
    tangents: np.ndarray
    triangles: np.ndarray
    normal_map: np.ndarray
    normal_scale: float = 1.0

    def __post_init__(self):
        count = len(self.positions)
        for field, width in (("positions", 3), ("normals", 3), ("uvs", 2), ("tangents", 4)):
            array = getattr(self, field)
            if array.shape != (count, width):
                raise ValueError(f"`{field}` must have shape ({count}, {width}), "
                                 f"not {array.shape}")
        if self.triangles.ndim != 2 or self.triangles.shape[1] != 3:
            raise ValueError(f"`triangles` must have shape (f, 3), not {self.triangles.shape}")
        if len(self.triangles) and (self.triangles.min() < 0 or self.triangles.max() >= count):
            raise ValueError(f"`triangles` must index the {count} vertices, not "
                             f"{int(self.triangles.min())}..{int(self.triangles.max())}")
        nmap = self.normal_map
        if nmap.ndim != 3 or nmap.shape[2] != 3 or nmap.dtype != np.uint8:
            raise ValueError(f"`normal_map` must be (h, w, 3) uint8, not {nmap.dtype} "
                             f"{nmap.shape}")


def decode_normal_map(texels, scale=1.0):
    """uint8 texels (..., 3) to tangent-space vectors, glTF's way: ``2 c / 255 - 1``, x and y
    times ``scale``, then normalized."""
    v = texels.astype(np.float64) * (2.0 / 255.0) - 1.0
    if scale != 1.0:
        v[..., :2] *= scale
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def encode_normal_map(vectors):
    """Unit tangent-space vectors (..., 3) to uint8 texels, rounded to nearest."""
    return np.clip(np.rint((vectors + 1.0) * 127.5), 0, 255).astype(np.uint8)
