"""The classic tangent-space transform, written one operation at a time so that its cost can
be counted (:mod:`models.opcount`): the 3x3 product by the T, B, N rows (9 multiplications,
6 additions), then the normalization (6 multiplications, 2 additions, 1 square root,
1 division: one reciprocal of the length, then three products by it).
"""

import numpy as np

__all__ = ["classic_transform"]


def _dot(r, a):
    # r . a on columns: three products, two sums.
    return np.add(np.add(np.multiply(r[:, 0], a[:, 0]), np.multiply(r[:, 1], a[:, 1])),
                  np.multiply(r[:, 2], a[:, 2]))


def classic_transform(a, t, b, n):
    """``normalize((T.A, B.A, N.A))`` in float64 with explicit operations.

    Parameters
    ----------
    a, t, b, n : (m, 3) float64

    Returns
    -------
    out : (m, 3) float64, equal to :func:`models.reference.tbn_transform`
    """
    a, t, b, n = (np.asanyarray(v, dtype=np.float64) for v in (a, t, b, n))
    for name, v in (("a", a), ("t", t), ("b", b), ("n", n)):
        if v.ndim != 2 or v.shape[1] != 3:
            raise ValueError(f"`{name}` must have shape (m, 3), not {v.shape}")
    x, y, z = _dot(t, a), _dot(b, a), _dot(n, a)
    length2 = np.add(np.add(np.multiply(x, x), np.multiply(y, y)), np.multiply(z, z))
    inverse = np.divide(1.0, np.sqrt(length2))
    return np.stack([np.multiply(x, inverse), np.multiply(y, inverse),
                     np.multiply(z, inverse)], axis=-1)
