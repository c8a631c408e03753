"""The per-pixel frame work of docs/assets.md's cost table is the code's."""

import numpy as np

from tangent_unit.models.opcount import OpCounter
from tangent_unit.models.reference import random_unit_pairs
from tangent_unit.scenes.frame_cost import PIXEL_OPS, asset_pixel_frame, classic_pixel_frame

_NAMES = {"multiply": "multiplications", "add": "additions", "subtract": "additions",
          "power": "square_roots"}
#: Free: wiring, sign flips and the choice by a sign; the guard against a zero length.
_FREE = {"stack", "negative", "where", "less", "maximum"}


def _count(run, *arrays):
    counter = OpCounter()
    out = run(*(counter.wrap(a) for a in arrays))
    k = len(arrays[0])
    ops = dict.fromkeys(("multiplications", "additions", "square_roots"), 0.0)
    for op, method, site, elements in counter.calls:
        if op in _FREE:
            continue
        assert method == "__call__" and op in _NAMES, (op, method, site)
        ops[_NAMES[op]] += elements / k
    return ops, out


def test_classic_frame_count_is_the_codes():
    n, t = random_unit_pairs(64, seed=1)
    w = np.where(np.arange(64) % 2, -1.0, 1.0)
    ops, (tc, bc) = _count(classic_pixel_frame, n, t, w)
    assert ops == PIXEL_OPS["classic"]
    plain_t, plain_b = classic_pixel_frame(n, t, w)
    assert np.array_equal(np.asarray(tc), plain_t) and np.array_equal(np.asarray(bc), plain_b)
    # The frame is orthonormal and B = w N x T.
    assert np.allclose(np.sum(plain_t * n, axis=1), 0) and np.allclose(
        plain_b, w[:, None] * np.cross(n, plain_t))


def test_asset_frame_count_is_the_codes():
    cs = np.random.default_rng(2).normal(size=(64, 2))
    ops, out = _count(asset_pixel_frame, cs)
    assert ops == PIXEL_OPS["asset frame"]
    assert np.allclose(np.hypot(*np.asarray(out).T), 1)
