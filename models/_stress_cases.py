"""The stress cases (private: :mod:`models.stress` is the public face)."""

from dataclasses import dataclass
import zlib

import numpy as np

from .reference import normalize, unit_normal

__all__ = ["StressCase", "CASE_NAMES", "DEFAULT_COUNT", "UNIT_INPUT_TOLERANCE", "stress_cases"]

#: Random vectors in each randomly drawn case (the structured cases have their own sizes).
DEFAULT_COUNT = 1024
#: Intended vectors whose lengths are within this of 1 count as unit vectors (float64 noise).
UNIT_INPUT_TOLERANCE = 1e-12

#: The cases, in the order :func:`stress_cases` returns them.
CASE_NAMES = ("pole-band", "pole-exact", "non-unit-a", "non-unit-n", "a-equals-n",
              "a-minus-n", "a-perp-n", "axes", "extreme-codes", "zero", "signs",
              "out-of-range")


@dataclass(frozen=True, eq=False)
class StressCase:
    """One stress case.

    Attributes
    ----------
    name : str
    description : str
    a, n : (k, 3) int64, codes of ``config.in_format`` (always in range: the RTL can run them)
    a_float, n_float : (k, 3) float64, the intended vectors before quantization
    clipped : (k,) bool, True where encoding ``a_float`` or ``n_float`` saturated a component
        (the model's input conversion flags those :data:`~models.flags.Flag.CLIP`)
    """

    name: str
    description: str
    a: np.ndarray
    n: np.ndarray
    a_float: np.ndarray
    n_float: np.ndarray
    clipped: np.ndarray

    def __len__(self):
        return len(self.a)


def _rng(name):
    return np.random.default_rng(zlib.crc32(name.encode()))


def _sphere(rng, count):
    return normalize(rng.normal(size=(count, 3)))


def _make(config, name, description, a_float, n_float):
    a_float = np.ascontiguousarray(a_float, dtype=np.float64)
    n_float = np.ascontiguousarray(n_float, dtype=np.float64)
    a, clip_a = config.in_format.encode(a_float)
    n, clip_n = config.in_format.encode(n_float)
    clipped = clip_a.any(axis=1) | clip_n.any(axis=1)
    return StressCase(name, description, a, n, a_float, n_float, clipped)


def _pole_band(config, count):
    rng = _rng("pole-band")
    ny = rng.uniform(0.99, 1.0, count) * rng.choice([-1.0, 1.0], count)
    # The last codes below the pole and the pole itself, both signs, always.
    one = 1 << config.in_format.frac_bits
    edge = np.array([one - 2, one - 1, one], dtype=np.float64) * config.in_format.ulp
    ny = np.concatenate([ny, edge, -edge])
    n = unit_normal(ny, rng.uniform(-np.pi, np.pi, len(ny)))
    return _make(config, "pole-band", "unit N with |Ny| in [0.99, 1] (the last ROM cells "
                 "and the pole), random unit A", _sphere(rng, len(ny)), n)


def _pole_exact(config, count):
    rng = _rng("pole-exact")
    half = count // 2
    axes = np.concatenate([np.eye(3), -np.eye(3)])
    a = np.concatenate([_sphere(rng, half), axes, _sphere(rng, half), axes])
    ny = np.r_[np.ones(half + 6), -np.ones(half + 6)]
    n = np.zeros((len(a), 3))
    n[:, 1] = ny
    return _make(config, "pole-exact", "N = (0, +1, 0) and (0, -1, 0) exactly, random unit A "
                 "and the six axes", a, n)


def _non_unit(config, count, which):
    name = f"non-unit-{which}"
    rng = _rng(name)
    a, n = _sphere(rng, count), _sphere(rng, count)
    scale = rng.uniform(0.9, 1.1, (count, 1))
    if which == "a":
        a = a * scale
        text = "|A| from 0.9 to 1.1 (an unnormalized light or view vector), unit N"
    else:
        n = n * scale
        text = ("|N| from 0.9 to 1.1 (an interpolated vertex normal that was not "
                "normalized), unit A")
    return _make(config, name, text, a, n)


def _relation(config, count, name):
    rng = _rng(name)
    n = _sphere(rng, count)
    if name == "a-equals-n":
        a, text = n.copy(), "A = N, random unit N (exact result (0, 0, 1))"
    elif name == "a-minus-n":
        a, text = -n, "A = -N, random unit N (exact result (0, 0, -1))"
    else:
        a = normalize(np.cross(n, _sphere(rng, count)))
        text = "A perpendicular to N, both unit (exact result has z = 0)"
    return _make(config, name, text, a, n)


def _axes(config):
    axes = np.concatenate([np.eye(3), -np.eye(3)])
    a = np.repeat(axes, 6, axis=0)
    n = np.tile(axes, (6, 1))
    return _make(config, "axes", "A and N each one of the six axis vectors: components at "
                 "+-1 and 0 (36 pairs; N along y is the pole)", a, n)


def _extreme_codes(config, count):
    fmt = config.in_format
    values = np.array([fmt.min_code, -1, 0, 1, fmt.max_code], dtype=np.int64)
    grid = np.stack(np.meshgrid(values, values, values, indexing="ij"), axis=-1).reshape(-1, 3)
    rng = _rng("extreme-codes")
    pairs = rng.integers(0, len(grid), size=(count, 2))
    corners = [0, len(grid) - 1]                  # all at the most negative, all at the largest
    pairs = np.concatenate([[[i, j] for i in corners for j in corners], pairs])
    a = fmt.decode(grid[pairs[:, 0]])
    n = fmt.decode(grid[pairs[:, 1]])
    return _make(config, "extreme-codes", f"components at the largest and smallest codes "
                 f"({fmt.min_code}, -1, 0, 1, {fmt.max_code} of {fmt}), any mix: internal "
                 f"saturation", a, n)


def _zero(config, count):
    rng = _rng("zero")
    half = count // 2
    zeros = np.zeros((half, 3))
    a = np.concatenate([zeros, _sphere(rng, half), np.zeros((1, 3))])
    n = np.concatenate([_sphere(rng, half), zeros, np.zeros((1, 3))])
    return _make(config, "zero", "A = 0 with unit N (exact result 0), N = 0 with unit A "
                 "(no reference), and both 0", a, n)


def _signs(config, count):
    rng = _rng("signs")
    bases = max(1, count // 64)

    def away_from_axes(k):
        v = np.abs(_sphere(rng, 4 * k))
        return v[(v >= 0.2).all(axis=1)][:k]

    base_a, base_n = away_from_axes(bases), away_from_axes(bases)
    signs = np.array([[sx, sy, sz] for sx in (1, -1) for sy in (1, -1) for sz in (1, -1)],
                     dtype=np.float64)
    # Each base pair under all 8 x 8 sign patterns of A and N.
    a = base_a[:, None, None, :] * signs[None, :, None, :]
    n = base_n[:, None, None, :] * signs[None, None, :, :]
    a, n = np.broadcast_arrays(a, n)
    return _make(config, "signs", f"{bases} pairs of unit A, N with every component at least "
                 f"0.2 in size, under all 64 sign combinations", a.reshape(-1, 3),
                 n.reshape(-1, 3))


def _out_of_range(config, count):
    rng = _rng("out-of-range")
    limit = config.in_format.max_code * config.in_format.ulp
    a, n = _sphere(rng, count), _sphere(rng, count)
    factor = rng.uniform(1.5, 3.0, (count, 1)) * limit
    which = rng.integers(0, 3, count)
    a = np.where((which == 0)[:, None] | (which == 2)[:, None], a * factor, a)
    n = np.where((which == 1)[:, None] | (which == 2)[:, None], n * factor, n)
    return _make(config, "out-of-range", f"float A, N or both scaled 1.5 to 3 times past "
                 f"the range of {config.in_format} (+-{limit:.4f}): clipped on input, "
                 f"flagged CLIP", a, n)


def stress_cases(config, *, count=DEFAULT_COUNT):
    """The stress cases for ``config``, in the order of :data:`CASE_NAMES`.

    Parameters
    ----------
    config : Config
    count : int
        Random vectors in each randomly drawn case (the structured ones keep their sizes).

    Returns
    -------
    list of StressCase
        Deterministic: the same configuration and ``count`` give the same vectors.
    """
    if not isinstance(count, int) or isinstance(count, bool) or not 64 <= count <= 1 << 20:
        raise ValueError(f"`count` must be an integer between 64 and 1048576, not {count!r}")
    return [
        _pole_band(config, count),
        _pole_exact(config, count),
        _non_unit(config, count, "a"),
        _non_unit(config, count, "n"),
        _relation(config, count, "a-equals-n"),
        _relation(config, count, "a-minus-n"),
        _relation(config, count, "a-perp-n"),
        _axes(config),
        _extreme_codes(config, count),
        _zero(config, count),
        _signs(config, count),
        _out_of_range(config, count // 4),
    ]
