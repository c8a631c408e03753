"""The asset's own frame, carried per vertex: how a unit in the asset's frame
(``Config.frame = "asset"``) is fed, so that the asset's own normal map lights it.

The unit's frame about a reference axis E is T_u = normalize(E x N), B_u = N x T_u (at the
pole, where N lies along E, the frame with azimuth 0 that the ``axis`` pole policy outputs).
The asset's tangent T (made orthogonal to N) lies in the same plane: T = c T_u + s B_u. Each
triangle corner carries (c, s) of its vertex about the triangle's axis and the handedness w;
per pixel they are interpolated like any vertex attribute (perspective-correct), rounded to
the unit's ``frame_format`` and fed to the unit beside A and N, which outputs
``(c x + s y, w (c y - s x), z)``: the classic path's tangent-space vector, without T, B or a
normalization per pixel.

The axis of each triangle (:func:`choose_axes`) is the one of x, y, z about which the
interpolated (c, s) best follows the true angle inside the triangle (measured at
:data:`SAMPLES`); so the pole of the chosen axis is never inside a triangle, and a triangle
whose normals turn fast (a bevel) takes the axis about which its frame turns least. The
driver permutes A and N into the unit's order for the triangle's axis (:mod:`models.axes`):
a 3:1 multiplexer on each of the six inputs, or three configurations of the unit.
"""

from dataclasses import dataclass

import numpy as np

from tangent_unit.models.axes import AXES, axis_index
from .convert import unit_frame
from .frame_cost import asset_pixel_frame

__all__ = ["SAMPLES", "corner_angles", "choose_axes", "AssetFrames", "asset_frames",
           "pixel_frames", "pixel_angle_error", "frame_angles"]

#: Barycentric points of a triangle at which the interpolated angle is compared with the
#: true one when the axis is chosen: the centroid, the edge midpoints, points near the corners.
SAMPLES = np.array([[1 / 3, 1 / 3, 1 / 3], [0.5, 0.5, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5],
                    [2 / 3, 1 / 6, 1 / 6], [1 / 6, 2 / 3, 1 / 6], [1 / 6, 1 / 6, 2 / 3],
                    [0.8, 0.1, 0.1], [0.1, 0.8, 0.1], [0.1, 0.1, 0.8]])


def frame_angles(n, t, axis):
    """(c, s) (k,) each of tangents ``t`` (k, 3) about normals ``n`` (k, 3; normalized here:
    a refined mesh's midpoints carry unnormalized averages) in the unit's frame about
    ``axis``, the tangent made orthogonal to N first, and N's distance from the axis's pole."""
    n = n / np.linalg.norm(n, axis=-1, keepdims=True)
    tu, bu = unit_frame(n, axis)
    # |E x N|: how far N is from the axis's pole.
    pole = np.sqrt(np.maximum(1.0 - n[:, axis_index(axis)] ** 2, 0.0))
    t = t - n * np.sum(t * n, axis=-1, keepdims=True)
    t = t / np.linalg.norm(t, axis=-1, keepdims=True)
    return np.sum(t * tu, axis=-1), np.sum(t * bu, axis=-1), pole


def corner_angles(mesh, axis):
    """(v,) cosine and sine of each vertex's tangent about ``axis`` (the unit's frame)."""
    c, s, _ = frame_angles(mesh.normals, mesh.tangents[:, :3], axis)
    return c, s


def choose_axes(mesh):
    """The axis (index into :data:`models.axes.AXES`) of each triangle, and its error.

    Returns
    -------
    axes : (f,) int64
    error : (f,) float64, the largest angle (radians) between the interpolated and the true
        frame at :data:`SAMPLES` about the chosen axis
    """
    tri = mesh.triangles
    normals, tangents = mesh.normals[tri], mesh.tangents[tri, :3]
    errors = []
    for axis in AXES:
        c, s = corner_angles(mesh, axis)
        cc, ss = c[tri], s[tri]
        worst = np.zeros(len(tri))
        for b in SAMPLES:
            n = np.einsum("c,fcd->fd", b, normals)
            n /= np.linalg.norm(n, axis=1, keepdims=True)
            tc, ts, pole = frame_angles(n, np.einsum("c,fcd->fd", b, tangents), axis)
            ic, is_ = cc @ b, ss @ b
            length = np.hypot(ic, is_)
            cos = (tc * ic + ts * is_) / np.maximum(length, 1e-300)
            err = np.arccos(np.clip(cos, -1.0, 1.0))
            # Near a pole (inside the triangle) or where the corners' angles cancel, no
            # interpolation serves.
            err = np.where((pole < 1e-3) | (length < 1e-3), np.pi, err)
            worst = np.maximum(worst, err)
        errors.append(worst)
    errors = np.stack(errors, axis=1)
    axes = np.argmin(errors, axis=1)
    return axes, errors[np.arange(len(tri)), axes]


@dataclass(frozen=True)
class AssetFrames:
    """What a mesh's driver feeds a unit in the asset's frame.

    Attributes
    ----------
    axes : (f,) int64, each triangle's axis (index into :data:`models.axes.AXES`)
    error : (f,) float64, the chosen axis's interpolation error (radians, :func:`choose_axes`)
    corners : (f, 3, 2) float64, (c, s) of each triangle corner about its triangle's axis
    handed : (f, 3) float64, the corners' handedness w (+-1)
    vertices : int, distinct (vertex, axis) pairs: the vertices a renderer stores once a
        vertex shared by triangles of different axes is split, one (c, s, w) each
    """

    axes: np.ndarray
    error: np.ndarray
    corners: np.ndarray
    handed: np.ndarray
    vertices: int


def asset_frames(mesh):
    """The per-triangle axes and the per-corner (c, s, w) of ``mesh``.

    Returns
    -------
    AssetFrames
    """
    axes, error = choose_axes(mesh)
    tri = mesh.triangles
    corners = np.empty((len(tri), 3, 2))
    for k, axis in enumerate(AXES):
        c, s = corner_angles(mesh, axis)
        pick = axes == k
        corners[pick, :, 0] = c[tri[pick]]
        corners[pick, :, 1] = s[tri[pick]]
    return AssetFrames(axes=axes, error=error, corners=corners, handed=mesh.tangents[tri, 3],
                       vertices=int(len(np.unique(tri * 3 + axes[:, None]))))


def pixel_frames(frames, streams, *, renormalize=True):
    """Per covered pixel: its axis index and the interpolated (c, s, w).

    Parameters
    ----------
    frames : AssetFrames
    streams : PixelStreams
    renormalize : bool, scale the interpolated (c, s) to unit length (a chord of the
        corners' angles is shorter than 1)

    Returns
    -------
    axes : (k,) int64
    frame : (k, 3) float64, c, s, w
    """
    tri = streams.triangle
    cs = np.einsum("kc,kcd->kd", streams.weight, frames.corners[tri])
    if renormalize:
        cs = asset_pixel_frame(cs)
    w = np.where(np.sum(streams.weight * frames.handed[tri], axis=1) < 0, -1.0, 1.0)
    return frames.axes[tri], np.concatenate([cs, w[:, None]], axis=1)


def pixel_angle_error(frames, streams):
    """(k,) radians between each pixel's interpolated, renormalized (c, s) and the angle of
    the classic path's own tangent (the interpolated tangent made orthogonal to the
    interpolated normal, ``streams.tangent``) about its triangle's axis."""
    axes, frame = pixel_frames(frames, streams)
    out = np.zeros(len(axes))
    for k, axis in enumerate(AXES):
        keep = axes == k
        c, s, _ = frame_angles(streams.normal[keep], streams.tangent[keep], axis)
        cos = c * frame[keep, 0] + s * frame[keep, 1]
        out[keep] = np.arccos(np.clip(cos, -1.0, 1.0))
    return out
