"""The stream interface of the exported Verilog of every preset's timing-closed form, proven
as test_formal.py proves the drawn forms' (and its planted bugs: the credit, the output FIFO,
the delay memories)."""

import pytest

from tangent_unit.sim import formal
from ._formal import PLANTED, PRESETS, fails_on_a_planted_bug, proven_by_induction

FORM = "closed"


@pytest.mark.slow
@pytest.mark.parametrize("props", formal.TASKS, ids="-".join)
@pytest.mark.parametrize("name", PRESETS)
def test_proven_by_induction(name, props, tmp_path):
    proven_by_induction(name, FORM, props, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("name, mutation, props",
                         [(n, m, p) for n, f, m, p in PLANTED if f == FORM])
def test_each_property_fails_on_a_planted_bug(name, mutation, props, tmp_path):
    fails_on_a_planted_bug(name, FORM, mutation, props, tmp_path)
