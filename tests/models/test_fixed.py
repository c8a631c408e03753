import numpy as np
import pytest

from tangent_unit.models.fixed import FixedFormat


def test_parse_and_properties():
    f = FixedFormat.parse("s1.14")
    assert (f.width, f.min_code, f.max_code, str(f)) == (16, -32768, 32767, "s1.14")
    u = FixedFormat.parse("u5.11")
    assert (u.width, u.min_code, u.max_code) == (16, 0, 65535)


def test_encode_rounds_and_saturates():
    f = FixedFormat.parse("s1.14")
    codes, clipped = f.encode([1.0, -1.0, 0.5 / 16384, -0.5 / 16384, 2.5, -3.0])
    assert codes.tolist() == [16384, -16384, 1, 0, 32767, -32768]
    assert clipped.tolist() == [False, False, False, False, True, True]


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_encode_rejects_non_finite(bad):
    with pytest.raises(ValueError, match=r"^input values must be finite, not (nan|inf|-inf) "
                                         r"\(at index \(1,\)\)$"):
        FixedFormat.parse("s1.14").encode([0.0, bad])


def test_format_errors():
    with pytest.raises(ValueError, match=r"^`frac_bits` must be an integer between 0 and 40, "
                                         r"not -1$"):
        FixedFormat(True, 1, -1)
    with pytest.raises(ValueError, match=r"^format s30\.30 must be between 2 and 48 bits wide, "
                                         r"not 61$"):
        FixedFormat(True, 30, 30)
