"""The classic baseline's bit-exact model, its float64 truth and its inputs.

The model runs the baseline's graph (:func:`models.families.classic.datapath.classic_datapath`) with
the evaluator every preset uses (:mod:`models.evaluate`): integer codes in, codes and flags
out, the contract the RTL matches bit for bit.

The truth is the same classic computation in float64 on the unrounded inputs,
:func:`models.reference.tbn_transform`: normalize((T . A, B . A, N . A)).

The inputs (:func:`frame_inputs`, :func:`frames_about`) are what per-pixel interpolation
hands the classic path: a unit A and the pixel's frame, the barycentric blend of the three
vertex frames of its triangle. The pixel's surface frame is orthonormal, with a unit normal
N0 (with A, the presets' random unit pair: uniform on the sphere) and a tangent at a uniform
azimuth about it; each vertex frame is it
turned by a uniform angle up to ``spread`` about a uniform axis; the barycentric weights are
uniform over the triangle. So the rows are shorter than 1 (a blend of unit vectors) and not
quite orthogonal, and the result needs its normalization; A' = (T . A, B . A, N . A) is
from cos(spread) to 1 long (:func:`frame_inputs` says why), the error budget's contract
(:mod:`models.families.classic.bound`).
"""

import numpy as np

from tangent_unit.models.fixed_model import CHUNK, as_codes, run_vectors
from tangent_unit.models.reference import normalize, random_unit_pairs, tbn_transform
from .bound import SPREAD

__all__ = ["classic_codes", "classic_reference", "classic_errors_of", "classic_model_errors",
           "frame_inputs", "frames_about", "encode_frames", "SPREAD"]



def classic_codes(a, t, b, n, config, *, chunk=CHUNK):
    """Run the baseline on integer codes.

    Parameters
    ----------
    a, t, b, n : (m, 3) integer, codes of ``config.in_format``. Codes outside the format are
        clipped to it and flagged :data:`~models.flags.Flag.CLIP`.
    config : ClassicConfig

    Returns
    -------
    FixedResult
    """
    vectors = [as_codes(v, name) for v, name in ((a, "a"), (t, "t"), (b, "b"), (n, "n"))]
    shapes = {v.shape for v in vectors}
    if len(shapes) != 1:
        raise ValueError(f"`a`, `t`, `b` and `n` must have the same shape, not "
                         f"{', '.join(str(v.shape) for v in vectors)}")
    return run_vectors(vectors, config, chunk=chunk)


def classic_reference(a, t, b, n):
    """The float64 truth: normalize((T . A, B . A, N . A)) of the unrounded inputs."""
    return tbn_transform(a, t, b, n)


def encode_frames(a, t, b, n, config):
    """Float (m, 3) vectors to codes of ``config.in_format`` (to nearest, saturated)."""
    return tuple(config.in_format.encode(v)[0] for v in (a, t, b, n))


def classic_errors_of(a, t, b, n, config):
    """Per vector: the largest absolute output error of the model against the float64
    truth, and the model's flags.

    Parameters
    ----------
    a, t, b, n : (m, 3) float64 (rounded to ``config.in_format`` here)

    Returns
    -------
    error : (m,) float64
    flags : (m,) int64
    """
    result = classic_codes(*encode_frames(a, t, b, n, config), config)
    out = config.out_format.decode(result.codes)
    return np.abs(out - classic_reference(a, t, b, n)).max(axis=1), result.flags


def _rotations(axis, angle):
    """(m, 3, 3) rotation matrices (Rodrigues) about unit ``axis`` by ``angle``."""
    k = np.zeros((len(axis), 3, 3))
    k[:, 0, 1], k[:, 0, 2], k[:, 1, 2] = -axis[:, 2], axis[:, 1], -axis[:, 0]
    k -= k.transpose(0, 2, 1)
    s, c = np.sin(angle)[:, None, None], np.cos(angle)[:, None, None]
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def frames_about(a, n0, *, seed=0, spread=SPREAD):
    """The inputs of the classic path for given unit vectors: A itself, and the interpolated
    frame of a pixel whose surface normal is the unit ``n0`` (see the module docstring; the
    tangent's azimuth, the vertex turns and the weights are drawn from ``seed``).

    Parameters
    ----------
    a, n0 : (m, 3) float64 unit vectors (the presets' A and N: the same vectors compare)

    Returns
    -------
    a, t, b, n : (m, 3) float64
    """
    a, n0 = np.asarray(a, dtype=np.float64), np.asarray(n0, dtype=np.float64)
    if a.ndim != 2 or a.shape[1:] != (3,) or n0.shape != a.shape:
        raise ValueError(f"`a` and `n0` must have one shape (m, 3), not {a.shape} and "
                         f"{n0.shape}")
    count = len(a)
    # A stream of its own: the one random_unit_pairs(seed) drew A and N from must not turn
    # up again as the tangents.
    rng = np.random.default_rng([seed, 1])
    t0 = normalize(np.cross(n0, rng.normal(size=(count, 3))))
    frame = np.stack([t0, np.cross(n0, t0), n0], axis=1)         # rows T0, B0, N0
    weights = rng.dirichlet(np.ones(3), size=count)
    blend = np.zeros_like(frame)
    for k in range(3):
        turn = _rotations(normalize(rng.normal(size=(count, 3))),
                          rng.uniform(0.0, spread, size=count))
        blend += weights[:, k, None, None] * (frame @ turn.transpose(0, 2, 1))
    return a, blend[:, 0], blend[:, 1], blend[:, 2]


def frame_inputs(count, *, seed=0, spread=SPREAD):
    """``count`` seeded inputs of the classic path: :func:`frames_about` the unit pairs of
    :func:`models.reference.random_unit_pairs` (``seed``), the presets' vectors.

    Every row and every A' = M a is from cos(spread) to 1 long: a blend of unit vectors each
    turned by at most ``spread`` from the unit vector r0 has r0 . (blend) >= cos(spread),
    and M = F sum_k w_k Q_k^T (F orthonormal, Q_k the vertex turns) has |M a| >= a . sum_k
    w_k Q_k^T a >= cos(spread) and |M a| <= sum_k w_k |Q_k^T a| = 1.

    Returns
    -------
    a, t, b, n : (count, 3) float64
    """
    if not isinstance(count, int) or isinstance(count, bool) or count < 0:
        raise ValueError(f"`count` must be an int >= 0, not {count!r}")
    return frames_about(*random_unit_pairs(count, seed=seed), seed=seed, spread=spread)


def classic_model_errors(config, a, n0, *, seed=0):
    """Per vector: the baseline's largest component error against its float64 truth, on the
    frames :func:`frames_about` builds around the unit normals ``n0`` (the shape of the
    benchmark's ``model_errors``: band it by ``n0``'s |Ny|)."""
    error, _ = classic_errors_of(*frames_about(a, n0, seed=seed), config)
    return error
