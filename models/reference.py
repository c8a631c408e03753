"""Float64 references of the transform, vectorized over ``(..., 3)`` arrays.

(a) :func:`polar_rotation`: the literal two rotations by the polar angles of N, equations
(1)-(5) of the paper. (b) :func:`closed_form`: formula (9). (c) :func:`tbn_transform`: the
classic transform by the T, B, N rows, with normalization. (d) :func:`inverse_transform`:
tangent space back to object space. :func:`implicit_frame` is the T, B that (a) and (b) use.
"""

import numpy as np

from .axes import to_unit_axes

__all__ = ["polar_angles", "polar_rotation", "closed_form", "implicit_frame", "tbn_transform",
           "inverse_transform", "normalize", "unit_normal", "random_unit_pairs",
           "asset_rotation", "random_frames"]


def _vec(x, name):
    x = np.asarray(x, dtype=np.float64)
    if x.shape[-1:] != (3,):
        raise ValueError(f"`{name}` must have shape (..., 3), not {x.shape}")
    return x


def normalize(v):
    """``v / |v|`` along the last axis."""
    v = _vec(v, "v")
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def unit_normal(ny, beta):
    """The unit normal with y component ``ny`` and azimuth ``beta`` (equation (1) with
    sin(alpha) = ny): ``(..., 3)`` from arrays of one shape."""
    ny = np.asarray(ny, dtype=np.float64)
    horiz = np.sqrt(1.0 - ny * ny)
    return np.stack([horiz * np.sin(beta), ny, horiz * np.cos(beta)], axis=-1)


def random_unit_pairs(count, *, seed=0):
    """``count`` pairs of independent unit vectors A, N, uniform on the sphere (seeded).

    Returns
    -------
    a, n : (count, 3) float64
    """
    rng = np.random.default_rng(seed)
    return normalize(rng.normal(size=(count, 3))), normalize(rng.normal(size=(count, 3)))


def polar_angles(n):
    """Elevation ``alpha = arcsin(Ny)`` and azimuth ``beta = atan2(Nx, Nz)``, equation (2)."""
    n = _vec(n, "n")
    return np.arcsin(np.clip(n[..., 1], -1.0, 1.0)), np.arctan2(n[..., 0], n[..., 2])


def polar_rotation(a, n):
    """Rotate ``a`` about y by the azimuth of ``n``, then about x by its elevation.

    ``n`` must be a unit vector; the result is ``a`` in the frame where ``n = (0, 0, 1)``.
    """
    a = _vec(a, "a")
    alpha, beta = polar_angles(n)
    cb, sb, ca, sa = np.cos(beta), np.sin(beta), np.cos(alpha), np.sin(alpha)
    x1 = a[..., 0] * cb - a[..., 2] * sb
    y1 = a[..., 1]
    z1 = a[..., 0] * sb + a[..., 2] * cb
    return np.stack([x1, y1 * ca - z1 * sa, y1 * sa + z1 * ca], axis=-1)


def closed_form(a, n, *, axis="y"):
    """Formula (9): Axyz = A.N, R = 1/sqrt(1 - Ny^2), out = ((Ax Nz - Az Nx) R,
    (Ay - Ny Axyz) R, Axyz). Infinite or NaN at |Ny| = 1. With another reference ``axis``
    (:mod:`models.axes`), of the world vectors read in the unit's order for it."""
    a, n = _vec(a, "a"), _vec(n, "n")
    if axis != "y":
        a, n = to_unit_axes(a, axis), to_unit_axes(n, axis)
    axyz = np.sum(a * n, axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = 1.0 / np.sqrt(1.0 - n[..., 1] ** 2)
        x = (a[..., 0] * n[..., 2] - a[..., 2] * n[..., 0]) * r
        y = (a[..., 1] - n[..., 1] * axyz) * r
    return np.stack([x, y, axyz], axis=-1)


def implicit_frame(n):
    """T = normalize(Y x N) = (Nz, 0, -Nx) R and B = N x T: the frame of (a) and (b)."""
    n = _vec(n, "n")
    with np.errstate(divide="ignore", invalid="ignore"):
        r = 1.0 / np.sqrt(1.0 - n[..., 1] ** 2)
    t = np.stack([n[..., 2] * r, np.zeros_like(r), -n[..., 0] * r], axis=-1)
    return t, np.cross(n, t)


def tbn_transform(a, t, b, n):
    """Classic: ``normalize((T.A, B.A, N.A))``: 9 multiplications and 6 additions, then the
    normalization (6 multiplications, 2 additions, a square root and a division)."""
    a, t, b, n = _vec(a, "a"), _vec(t, "t"), _vec(b, "b"), _vec(n, "n")
    out = np.stack([np.sum(t * a, axis=-1), np.sum(b * a, axis=-1), np.sum(n * a, axis=-1)],
                   axis=-1)
    return normalize(out)


def inverse_transform(v, n):
    """Tangent space back to object space: ``x T + y B + z N`` in the implicit frame of ``n``
    (the transpose of the rotation, since the frame is orthonormal)."""
    v = _vec(v, "v")
    t, b = implicit_frame(n)
    n = _vec(n, "n")
    return v[..., 0:1] * t + v[..., 1:2] * b + v[..., 2:3] * n


def asset_rotation(out, frame):
    """The unit frame's tangent-space vectors ``out`` (..., 3) in the asset's frame:
    ``frame`` (..., 3) holds the cosine c and sine s of the asset's tangent about N in the
    unit's frame and its handedness w (+-1): ``(c x + s y, w (c y - s x), z)``."""
    out, frame = _vec(out, "out"), _vec(frame, "frame")
    c, s, w = frame[..., 0], frame[..., 1], frame[..., 2]
    x, y = out[..., 0], out[..., 1]
    return np.stack([c * x + s * y, w * (c * y - s * x), out[..., 2]], axis=-1)


def random_frames(count, *, seed=0):
    """``count`` random asset frames for a unit in the asset's frame (seeded): the cosine and
    sine of an angle uniform in [-pi, pi) and a handedness of +-1, (count, 3) float64 (what
    :func:`models.fixed_model.encode_frame` takes)."""
    rng = np.random.default_rng(seed)
    theta = rng.uniform(-np.pi, np.pi, count)
    return np.stack([np.cos(theta), np.sin(theta), rng.choice([-1.0, 1.0], count)], axis=1)
