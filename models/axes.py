"""The reference axis: which world axis plays the paper's y.

Formula (9) builds the frame T = normalize(Y x N) around a fixed reference axis, and is
singular where N lies along it (shared/SPEC.md section 3). A configuration may name another
world axis (``Config.axis``): the unit then reads its inputs through the cyclic permutation
that brings that axis to the paper's y, ``(x, y, z) -> (z, x, y)`` for ``"x"`` and ``(y, z,
x)`` for ``"z"``. A cyclic permutation is a rotation, so the unit still computes a rotation
into tangent space, of the frame T = normalize(E x N) with E the named axis; the outputs
are tangent-space components and need no permutation back. In hardware it is wiring: the
input ports feed other operands and nothing else changes.

>>> import numpy as np
>>> to_unit_axes(np.array([1.0, 2.0, 3.0]), "x")
array([3., 1., 2.])
>>> from_unit_axes(to_unit_axes(np.array([1.0, 2.0, 3.0]), "z"), "z")
array([1., 2., 3.])
"""

import numpy as np

__all__ = ["AXES", "axis_index", "unit_order", "to_unit_axes", "from_unit_axes"]

#: The reference axes a configuration can name (``Config.axis``); ``"y"`` is the paper's.
AXES = ("x", "y", "z")

#: axis -> the world component each of the unit's x, y, z components reads.
_ORDER = {"x": (2, 0, 1), "y": (0, 1, 2), "z": (1, 2, 0)}


def axis_index(axis):
    """The world component (0, 1, 2) along ``axis``."""
    return AXES.index(axis)


def unit_order(axis):
    """The world component each of the unit's x, y, z reads: a cyclic permutation."""
    return _ORDER[axis]


def to_unit_axes(v, axis):
    """World vectors ``v`` (..., 3) in the unit's input order for ``axis``."""
    return np.asarray(v)[..., list(_ORDER[axis])]


def from_unit_axes(v, axis):
    """The inverse of :func:`to_unit_axes`."""
    inverse = np.argsort(_ORDER[axis])
    return np.asarray(v)[..., list(inverse)]
