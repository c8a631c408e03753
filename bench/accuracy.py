"""The error side of the benchmark: each unit's error against float64, per |Ny| band, beside
the floor that no datapath on the same rounded inputs can beat.

Every unit is measured on the same vectors (:func:`bench_vectors`): unit A and N, with |Ny|
drawn three ways so that every band is well populated (uniform on the sphere, |Ny| uniform,
and 1 - |Ny| log-uniform down to 2^-20 so that the last bands hold as many vectors as the
first), and N = (0, +-1, 0) exactly. The stress cases of :mod:`models.stress` whose inputs are
unit vectors are added per configuration. The truth is
:func:`~models.reference.polar_rotation` of the unrounded A and N, taken at the pole to be the
frame of azimuth 0 (what the ``axis`` pole policy outputs), as the stress suite does.

The floor (:func:`floor_errors`) is float64 exact arithmetic on the rounded inputs, with the
rounded N renormalized: the error that comes from the input format alone. Beside it
``formula9`` is the same without the renormalization, the floor of a datapath that trusts
|N| = 1 as formula (9) does.
"""

import numpy as np

from tangent_unit.models.fixed_model import decode_frame, encode_frame, transform_codes
from tangent_unit.models.flags import in_asset_frame
from tangent_unit.models.reference import asset_rotation, normalize, polar_rotation, random_frames
from tangent_unit.models.stress import UNIT_INPUT_TOLERANCE, stress_cases

__all__ = ["BANDS", "band_key", "bench_vectors", "reference", "errors_by_band", "model_errors",
           "bench_frames",
           "floor_errors", "float32_formula9", "unit_stress_vectors", "QUANTILE"]

#: The |Ny| bands: each is |Ny| <= its bound (the true, unrounded Ny); 1 is every vector.
BANDS = (0.5, 0.9, 0.99, 0.999, 1.0)
#: The percentile reported beside the worst case.
QUANTILE = 0.999
#: The smallest 1 - |Ny| of the log-uniform draw.
_LOG_LOW = 2.0 ** -20


def band_key(ny_max):
    """The JSON key of a band: ``"0.5"``, ..., ``"1"``."""
    return f"{ny_max:g}"


def _unit_normals(ny, rng):
    beta = rng.uniform(-np.pi, np.pi, size=len(ny))
    horiz = np.sqrt(np.maximum(1.0 - ny * ny, 0.0))
    return np.stack([horiz * np.sin(beta), ny, horiz * np.cos(beta)], axis=1)


def bench_vectors(count, *, seed=0):
    """``count`` pairs of each kind (3 * count + the poles): unit A, N as float64 (m, 3).

    Raises
    ------
    ValueError
        ``count`` is not a positive integer.
    """
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise ValueError(f"`count` must be a positive integer, not {count!r}")
    rng = np.random.default_rng(seed)
    sign = lambda k: rng.choice([-1.0, 1.0], size=k)    # noqa: E731
    n_sphere = normalize(rng.normal(size=(count, 3)))
    n_flat = _unit_normals(rng.uniform(0.0, 1.0, size=count) * sign(count), rng)
    u = np.exp(rng.uniform(np.log(_LOG_LOW), 0.0, size=count))
    n_log = _unit_normals((1.0 - u) * sign(count), rng)
    poles = max(count // 100, 2)
    n_pole = np.zeros((poles, 3))
    n_pole[:, 1] = np.where(np.arange(poles) % 2 == 0, 1.0, -1.0)
    n = np.concatenate([n_sphere, n_flat, n_log, n_pole])
    a = normalize(rng.normal(size=(len(n), 3)))
    return a, n


def reference(a, n):
    """polar_rotation of A and the normalized N; at |Ny| = 1 the frame of azimuth 0 (adding
    0.0 turns -0.0 into +0.0, so that atan2 gives 0 there)."""
    return polar_rotation(a, normalize(n) + 0.0)


def unit_stress_vectors(config):
    """The stress cases' vectors whose intended A and N are unit vectors (float64)."""
    a, n = [], []
    for case in stress_cases(config):
        keep = ((np.abs(np.linalg.norm(case.a_float, axis=1) - 1.0) <= UNIT_INPUT_TOLERANCE)
                & (np.abs(np.linalg.norm(case.n_float, axis=1) - 1.0) <= UNIT_INPUT_TOLERANCE))
        a.append(case.a_float[keep])
        n.append(case.n_float[keep])
    return np.concatenate(a), np.concatenate(n)


def errors_by_band(error, ny, *, bands=BANDS):
    """``{band key: {"worst", "p999", "vectors", "nonfinite"}}`` of per-vector errors by true
    |Ny|; an error that is not finite (float32 divides by zero at the pole) is counted in
    ``nonfinite`` and left out of the statistics."""
    out = {}
    for ny_max in bands:
        inside = error[np.abs(ny) <= ny_max]
        finite = inside[np.isfinite(inside)]
        out[band_key(ny_max)] = {
            "worst": float(finite.max()) if len(finite) else None,
            "p999": float(np.quantile(finite, QUANTILE)) if len(finite) else None,
            "vectors": int(len(inside)),
            "nonfinite": int(len(inside) - len(finite)),
        }
    return out


def model_errors(config, a, n):
    """Per vector: the bit-exact model's largest component error against :func:`reference`
    (for a unit in the asset's frame, each vector with a random angle and handedness,
    :func:`bench_frames`, the reference rotated by the same decoded codes)."""
    fmt = config.in_format
    frame = bench_frames(config, len(a))
    result = transform_codes(fmt.encode(a)[0], fmt.encode(n)[0], config, frame=frame)
    out = config.out_format.decode(result.codes)
    truth = reference(a, n)
    if frame is not None:
        truth = asset_rotation(truth, decode_frame(frame, config))
    return np.abs(out - truth).max(axis=1)


def bench_frames(config, count, *, seed=1):
    """The fc, fs codes and fw bits of ``count`` random angles and handedness signs for a
    unit in the asset's frame (seeded); None for the others."""
    if not in_asset_frame(config):
        return None
    return encode_frame(random_frames(count, seed=seed), config)


def floor_errors(in_format, a, n):
    """Per vector: ``{"floor": ..., "formula9": ...}``, the errors of float64 exact arithmetic
    on the inputs rounded to ``in_format`` (the rounded N renormalized, or not)."""
    a_hat = in_format.decode(in_format.encode(a)[0])
    n_hat = in_format.decode(in_format.encode(n)[0])
    truth = reference(a, n)
    renormalized = np.abs(reference(a_hat, n_hat) - truth).max(axis=1)
    # Formula (9) on the rounded inputs as they are: z = A.N, x = (Ax Nz - Az Nx) R,
    # y = (Ay - Ny z) R, R = 1 / sqrt(1 - Ny^2); the frame of azimuth 0 at |Ny| = 1.
    ax, ay, az = a_hat.T
    nx, ny, nz = n_hat.T
    s = ax * nx + ay * ny + az * nz
    with np.errstate(divide="ignore", invalid="ignore"):
        r = 1.0 / np.sqrt(1.0 - ny * ny)
        f9 = np.stack([(ax * nz - az * nx) * r, (ay - ny * s) * r, s], axis=1)
    pole = ~np.isfinite(f9).all(axis=1)
    f9[pole] = reference(a_hat[pole], n_hat[pole])
    return {"floor": renormalized, "formula9": np.abs(f9 - truth).max(axis=1)}


def float32_formula9(a, n):
    """Formula (9) in float32 NumPy (the software a GPU would run), on float32 inputs."""
    a = a.astype(np.float32)
    n = n.astype(np.float32)
    ax, ay, az = a.T
    nx, ny, nz = n.T
    s = ax * nx + ay * ny + az * nz
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.float32(1.0) / np.sqrt(np.float32(1.0) - ny * ny)
        x = (ax * nz - az * nx) * r
        y = (ay - ny * s) * r
    return np.stack([x, y, s], axis=1)
