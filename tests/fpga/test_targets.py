import pytest

from fpga import TARGETS, target


def test_targets_by_name():
    assert target("ice40-up5k").dsp_cell == "SB_MAC16"
    assert target("ecp5-25k").dsp_cell == "MULT18X18D"
    assert set(TARGETS) == {"ice40-up5k", "ecp5-25k"}


def test_unknown_target():
    with pytest.raises(ValueError, match=r"^unknown target 'ecp5-85k'; expected one of "
                                         r"ice40-up5k, ecp5-25k; did you mean 'ecp5-25k'\?$"):
        target("ecp5-85k")
    with pytest.raises(ValueError, match=r"^unknown target 'xc7'; expected one of "
                                         r"ice40-up5k, ecp5-25k$"):
        target("xc7")


def test_capacity_names():
    up5k = target("ice40-up5k")
    assert (up5k.capacity["dsp"], up5k.capacity["lut"], up5k.capacity["bram"]) == (8, 5280, 30)
    ecp5 = target("ecp5-25k")
    assert (ecp5.capacity["dsp"], ecp5.capacity["lut"], ecp5.capacity["bram"]) == (28, 24288, 56)
