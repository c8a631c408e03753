"""Where a map converted to the unit's frame cannot serve: texels that several surfaces claim.

A texel holds one value. Where UV islands overlap (shared or tiled UVs, a mirrored half laid
onto the other), one texel serves several triangles, and a map converted into the unit's
frame (:mod:`scenes.convert`) serves them all only where their unit frames differ from their
MikkTSpace frames by the same rotation. :func:`uv_report` rasterizes the mesh in UV space on
the map's texel grid twice, the first-listed triangle winning once and the last-listed the
other time, and compares the two claimants of every texel: the rotation that takes the
asset's frame into the unit's (the angle of the asset's tangent about N in the unit's frame,
:func:`scenes.frames.corner_angles`' quantity at the texel, and the handedness).
"""

import numpy as np

from .convert import _barycentric
from .frames import frame_angles
from .raster import rasterize

__all__ = ["DISAGREE_DEGREES", "uv_report"]

#: Two claimants of a texel whose rotations differ by more than this (degrees), or whose
#: handedness differs, disagree: no converted value serves both.
DISAGREE_DEGREES = 5.0


def _claims(uv, width, height, order):
    """The triangle covering each texel centre, ties to the first (``order`` +1) or the last
    (-1) triangle listed: (h * w,) int64, -1 where none."""
    count = len(uv)
    depth = np.repeat(order * np.arange(count, dtype=np.float64), 3)
    tris = np.arange(3 * count).reshape(-1, 3)
    frags = rasterize(uv.reshape(-1, 2) * [width, height], depth, tris, width, height)
    owner = np.full(width * height, -1, dtype=np.int64)
    owner[frags.pixels] = frags.triangles
    return owner


def _rotation(mesh, uv, tri, texels, width, height, axis):
    """(k,) angle (radians) of the asset's tangent about N in the unit's frame, and the
    handedness, at texel centres ``texels`` of triangles ``tri``."""
    y, x = np.divmod(texels, width)
    centre = np.stack([(x + 0.5) / width, (y + 0.5) / height], axis=1)
    b = _barycentric(centre, uv[tri])
    corners = mesh.triangles[tri]
    n = np.einsum("kc,kcd->kd", b, mesh.normals[corners])
    t = np.einsum("kc,kcd->kd", b, mesh.tangents[corners, :3])
    c, s, _ = frame_angles(n, t, axis)
    handed = np.where(np.einsum("kc,kc->k", b, mesh.tangents[corners, 3]) < 0, -1.0, 1.0)
    return np.arctan2(s, c), handed


def uv_report(mesh, *, axis="y"):
    """How the mesh's UVs use its normal map.

    Returns
    -------
    dict, JSON-able: ``texels`` (covered by some triangle), ``shared`` (the fraction of them
    that two triangles claim), ``disagree`` (the fraction whose claimants' rotations into the
    unit's frame about ``axis`` differ: no converted value serves them), ``mirrored`` (the
    fraction of the triangles whose UV winding is the minority's: mirrored UVs) and
    ``verdict``: ``"converted map serves"`` or
    ``"shared or mirrored UVs: carry the asset's frame"``.
    """
    height, width = mesh.normal_map.shape[:2]
    uv = mesh.uvs[mesh.triangles]
    uv = uv - np.floor(uv.min(axis=1, keepdims=True))
    first = _claims(uv, width, height, 1)
    last = _claims(uv, width, height, -1)
    covered = np.flatnonzero(first >= 0)
    both = covered[first[covered] != last[covered]]
    angle_a, hand_a = _rotation(mesh, uv, first[both], both, width, height, axis)
    angle_b, hand_b = _rotation(mesh, uv, last[both], both, width, height, axis)
    turn = np.degrees(np.abs(np.angle(np.exp(1j * (angle_a - angle_b)))))
    disagree = (turn > DISAGREE_DEGREES) | (hand_a != hand_b)
    # A triangle's UV winding against the mesh's: the mirrored ones are the minority.
    e1, e2 = uv[:, 1] - uv[:, 0], uv[:, 2] - uv[:, 0]
    area = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    flat = area != 0
    mirrored = (float(min(np.mean(area[flat] > 0), np.mean(area[flat] < 0)))
                if flat.any() else 0.0)
    texels = len(covered)
    share = len(both) / texels if texels else 0.0
    wrong = int(disagree.sum()) / texels if texels else 0.0
    return {"texels": texels, "shared": round(share, 5), "disagree": round(wrong, 5),
            "mirrored": round(mirrored, 5),
            "verdict": ("shared or mirrored UVs: carry the asset's frame" if wrong > 0
                        else "converted map serves")}
