"""Inputs for the unit's own tests: unit vectors mixed with the pole and arbitrary codes."""

import numpy as np

from tangent_unit.models.reference import normalize, unit_normal

__all__ = ["mixed_inputs"]


def mixed_inputs(config, count, rng):
    """``count`` (a, n) code pairs: unit vectors, poles, near-pole normals, extreme codes."""
    fmt = config.in_format
    one = 1 << fmt.frac_bits

    a = fmt.encode(normalize(rng.normal(size=(count, 3))))[0]
    n = normalize(rng.normal(size=(count, 3)))
    quarter = count // 4
    # Near the pole: |ny| in [0.99, 1], both signs.
    ny = rng.uniform(0.99, 1.0, quarter) * rng.choice([-1, 1], quarter)
    n[:quarter] = unit_normal(ny, rng.uniform(0, 2 * np.pi, quarter))
    n = fmt.encode(n)[0]
    n[:8, 1] = [one, -one, fmt.max_code, fmt.min_code, one - 1, -(one - 1), 0, one // 2]
    n[:8, [0, 2]] = 0
    # Arbitrary codes (not unit vectors) saturate the intermediates.
    wild = slice(quarter, quarter + count // 8)
    shape = a[wild].shape
    a[wild] = rng.integers(fmt.min_code, fmt.max_code + 1, shape)
    n[wild] = rng.integers(fmt.min_code, fmt.max_code + 1, shape)
    return a, n

