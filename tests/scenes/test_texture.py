"""Texture lookups (scenes.texture.sample_bilinear) on a map that is not square: 3 rows by 5
columns, so that a width taken for a height (or the other way) reads another texel.

The texel of row r, column c holds 10 r + c^2 (every texel a different value, and a column's
step not the same everywhere), so each expected value below is worked out by hand from where
the UV falls: texel centres at u = (c + 0.5) / 5, v = (r + 0.5) / 3 (glTF: v = 0 is the top
row), bilinear between the four nearest centres, REPEAT across every edge."""

import numpy as np
import pytest

from tangent_unit.scenes.texture import sample_bilinear

H, W = 3, 5


def _map(channels=1):
    r, c = np.mgrid[:H, :W]
    value = (10 * r + c * c).astype(np.float64)
    # A second channel, the negative of the first: the channels are looked up together.
    return np.stack([value, -value][:channels], axis=-1)


def _at(u, v, texture=None):
    texture = _map() if texture is None else texture
    return sample_bilinear(texture, np.array([[u, v]], dtype=np.float64))[0]


@pytest.mark.parametrize("col, row", [(0, 0), (2, 1), (4, 0), (4, 2), (1, 2)])
def test_a_texel_centre_reads_that_texel(col, row):
    """The bug it exists for: u scaled by the height or v by the width (a square map hides
    it), or the flat index of a row taken with the height as its stride."""
    assert _at((col + 0.5) / W, (row + 0.5) / H)[0] == pytest.approx(10 * row + col * col,
                                                                       abs=1e-9)


def test_between_centres_is_bilinear():
    """The weights along u and along v each come from their own axis's size."""
    # u = 0.3: x = 0.3 * 5 - 0.5 = 1.0, column 1 exactly; v = 0.25: y = 0.25 * 3 - 0.5 =
    # 0.25, a quarter of the way from row 0 to row 1: 1 * 0.75 + 11 * 0.25.
    assert _at(0.3, 0.25)[0] == pytest.approx(3.5, abs=1e-9)
    # u = 0.6: x = 2.5, halfway between columns 2 and 3; v = 0.5: row 1: (14 + 19) / 2.
    assert _at(0.6, 0.5)[0] == pytest.approx(16.5, abs=1e-9)
    # u = 0.7: x = 3.0, column 3; v = 2/3: y = 1.5, halfway between rows 1 and 2:
    # (19 + 29) / 2.
    assert _at(0.7, 2.0 / 3.0)[0] == pytest.approx(24.0, abs=1e-9)


def test_the_edges_wrap_each_by_its_own_size():
    """REPEAT: left of column 0 is column 4 (the width), above row 0 is row 2 (the height).
    The bug it exists for: the neighbour's column wrapped by the height (or row by width)."""
    # u = 0: x = -0.5, halfway between column 4 (wrapped) and column 0, row 1: (26 + 10) / 2.
    assert _at(0.0, 0.5)[0] == pytest.approx(18.0, abs=1e-9)
    # v = 0: y = -0.5, halfway between row 2 (wrapped) and row 0, column 2: (24 + 4) / 2.
    assert _at(0.5, 0.0)[0] == pytest.approx(14.0, abs=1e-9)
    # The corner: the four corner texels, each a quarter: (0 + 16 + 20 + 36) / 4.
    assert _at(0.0, 0.0)[0] == pytest.approx(18.0, abs=1e-9)
    # u = 0.95: x = 4.25, a quarter from column 4 to column 0 (wrapped), row 0:
    # 16 * 0.75 + 0 * 0.25.
    assert _at(0.95, 1.0 / 6.0)[0] == pytest.approx(12.0, abs=1e-9)
    # v = 11/12: y = 2.25, a quarter from row 2 to row 0 (wrapped), column 1:
    # 21 * 0.75 + 1 * 0.25.
    assert _at(0.3, 11.0 / 12.0)[0] == pytest.approx(16.0, abs=1e-9)


def test_uvs_outside_the_unit_square_repeat():
    """A whole number of maps away is the same lookup, either way and along either axis."""
    for du, dv in ((1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -2.0), (3.0, -1.0)):
        assert _at(0.5 + du, 0.5 + dv)[0] == pytest.approx(14.0, abs=1e-9)
        assert _at(0.3 + du, 0.25 + dv)[0] == pytest.approx(3.5, abs=1e-9)


def test_every_channel_comes_from_the_same_texels():
    """Each channel of the lookup is that channel of the same weighted texels."""
    out = sample_bilinear(_map(2), np.array([[0.6, 0.5], [0.0, 0.0], [0.1, 0.5]]))
    assert out.shape == (3, 2)
    assert np.allclose(out[:, 0], [16.5, 18.0, 10.0], atol=1e-9)
    assert np.allclose(out[:, 1], -out[:, 0], atol=1e-12)
