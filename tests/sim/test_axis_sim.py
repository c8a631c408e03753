"""The RTL of a configuration about another reference axis: the permutation is wiring, the
outputs the model's bit for bit and within the budget about that axis."""

import pytest

from tangent_unit.models.config import preset
from tangent_unit.rtl.tangent_unit import TangentUnit
from tangent_unit.sim import random_vectors, simulate

pytestmark = pytest.mark.sim


@pytest.mark.parametrize("name, axis", [("paper-pipelined", "x"), ("accurate", "z")])
def test_the_rtl_about_an_axis_matches_the_model_and_the_budget(name, axis):
    config = preset(name).replace(axis=axis)
    a, n, floats = random_vectors(120, config, seed=21)
    result = simulate(a, n, config, floats=floats, p_in=0.3, p_out=0.3, seed=3)
    assert result.ok, result.summary()
    assert result.max_error > 0


def test_an_rtl_without_the_permutation_is_seen():
    # The fault: the unit about x built as the paper's y unit (the ports not re-wired).
    config = preset("paper-pipelined").replace(axis="x")
    a, n, floats = random_vectors(60, config, seed=22)
    result = simulate(a, n, config, floats=floats, seed=3,
                      unit=TangentUnit(preset("paper-pipelined")))
    assert result.count("bits") > 30 and result.count("budget") > 30
