"""The unit in the asset's frame (Config.frame = "asset"): its inputs, its model against
float64 within the computed bound, and the RTL bit for bit."""

import numpy as np
import pytest

from tangent_unit.models.budget import FRAME_TERM, bound_terms, error_bound
from tangent_unit.models.config import preset
from tangent_unit.models.fixed_model import (decode_frame, encode_frame, frame_codes,
                                             transform_codes, transform_floats)
from tangent_unit.models.reference import (asset_rotation, closed_form, random_frames,
                                           random_unit_pairs)

PAPER_ASSET = preset("paper").replace(name="paper-asset", frame="asset")


def test_frame_inputs_are_checked():
    with pytest.raises(ValueError, match=r"^`frame` must have shape \(2, 3\) \(fc, fs, fw a "
                                         r"vector\), not \(2, 2\)$"):
        frame_codes(np.zeros((2, 2), dtype=np.int64), 2, PAPER_ASSET)
    with pytest.raises(ValueError, match=r"^`frame` fc and fs must be codes of s1.9 "
                                         r"\(-1024..1023\), not 1024$"):
        frame_codes(np.array([[1024, 0, 0]]), 1, PAPER_ASSET)
    with pytest.raises(ValueError, match=r"^`frame` fw must be 0 or 1, not 2$"):
        frame_codes(np.array([[512, 0, 2]]), 1, PAPER_ASSET)
    with pytest.raises(ValueError, match=r"^`frame` is an input only of a unit in the asset's "
                                         r"frame; configuration 'paper' has `frame` 'unit'$"):
        transform_codes(np.zeros((1, 3), np.int64), np.zeros((1, 3), np.int64),
                        preset("paper"), frame=np.array([[512, 0, 0]]))


def test_identity_frame_is_the_unit_frame():
    a, n = random_unit_pairs(20000, seed=3)
    vectors = np.concatenate([a, n], axis=1)
    plain, _ = transform_floats(vectors, preset("paper"))
    same, _ = transform_floats(vectors, PAPER_ASSET)
    assert (plain == same).all()


@pytest.mark.parametrize("name", ["paper", "cheap", "floor"])
def test_model_within_its_bound_of_float64(name):
    config = preset(name).replace(name=f"{name}-asset", frame="asset",
                                  **({"multipliers": 10} if name == "floor" else {}))
    a, n = random_unit_pairs(200000, seed=7)
    band = np.abs(n[:, 1]) <= 0.9
    a, n = a[band], n[band]
    frame = random_frames(len(a), seed=8)
    out, result = transform_floats(np.concatenate([a, n], axis=1), config, frame=frame)
    ref = asset_rotation(closed_form(a, n), decode_frame(encode_frame(frame, config), config))
    error = np.abs(out - ref).max()
    bound = error_bound(config, 0.9)
    assert error <= bound
    assert bound_terms(config, 0.9).terms[FRAME_TERM] > 0
    # The rotation's gain is counted: the unit frame's own bound would not hold.
    assert error > error_bound(preset(name), 0.9) * 0.5


def test_mirroring_negates_y_only():
    a, n = random_unit_pairs(1000, seed=2)
    codes = PAPER_ASSET.in_format.encode(np.concatenate([a, n], axis=1))[0]
    one = 1 << PAPER_ASSET.frame_format.frac_bits
    plain = transform_codes(codes[:, :3], codes[:, 3:], PAPER_ASSET,
                            frame=np.tile([one, 0, 0], (1000, 1))).codes
    mirrored = transform_codes(codes[:, :3], codes[:, 3:], PAPER_ASSET,
                               frame=np.tile([one, 0, 1], (1000, 1))).codes
    assert (mirrored[:, [0, 2]] == plain[:, [0, 2]]).all()
    assert (np.abs(mirrored[:, 1] - -plain[:, 1]) <= 1).all()
    assert (mirrored[:, 1] != plain[:, 1]).any()


@pytest.mark.sim
@pytest.mark.parametrize("timing", ["drawn", "closed"])
def test_rtl_bit_exact_in_the_assets_frame(timing):
    from tangent_unit.sim.harness import simulate
    from tangent_unit.sim.vectors import random_vectors
    config = PAPER_ASSET.replace(timing=timing)
    a, n, floats = random_vectors(400, config, seed=4)
    frame = encode_frame(random_frames(len(a), seed=5), config)
    result = simulate(a, n, config, floats=floats, frame=frame, p_in=0.3, p_out=0.3, seed=1)
    assert not result.mismatches
    assert result.max_error <= result.error_bound and not result.budget_note
