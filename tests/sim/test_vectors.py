"""The simulation's input streams."""

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.families.formula9.rom import rom_cells
from tangent_unit.sim import random_vectors, rom_cell_vectors
from tests.tolerances import FLOAT_IDENTITY

pytestmark = pytest.mark.sim


def test_random_vectors_are_unit_and_encoded():
    config = preset("paper")
    a, n, floats = random_vectors(500, config, seed=3)
    assert a.shape == n.shape == (500, 3) and a.dtype == np.int64
    for v in (floats[:, :3], floats[:, 3:]):
        assert np.abs(np.linalg.norm(v, axis=1) - 1).max() <= FLOAT_IDENTITY
    codes, _ = config.in_format.encode(floats)
    np.testing.assert_array_equal(np.concatenate([a, n], axis=1), codes)
    again = random_vectors(500, config, seed=3)
    assert all(np.array_equal(x, y) for x, y in zip((a, n, floats), again))


@pytest.mark.parametrize("name", ["paper", "accurate"])
def test_rom_cell_vectors_hit_both_ends_of_every_cell(name):
    config = preset(name)
    a, n, address = rom_cell_vectors(config, seed=4)
    lo, hi, used = rom_cells(config)
    mag = np.abs(n[:, 1])
    np.testing.assert_array_equal(mag[0::2], lo[used])
    np.testing.assert_array_equal(mag[1::2], hi[used])
    np.testing.assert_array_equal(address, np.repeat(np.flatnonzero(used), 2))
    assert (n[:, 1] < 0).any() and (n[:, 1] > 0).any()


def test_bad_count():
    with pytest.raises(ValueError, match=r"^`count` must be an int >= 0, not -1$"):
        random_vectors(-1, preset("paper"))
