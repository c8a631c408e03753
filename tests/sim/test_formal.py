"""The stream interface of the exported Verilog of every preset as drawn, proven with
SymbiYosys and z3 (sim/formal.py): by k-induction (unbounded) for the timing, the II, the
hold of the whole stalled payload, the reset flush and the scoreboard of one symbolic vector;
and each property seen to fail on a planted bug in the Verilog text (the timing-closed forms:
test_formal_closed.py)."""

import dataclasses

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.sim import formal
from tangent_unit.sim.checks import stream_reference
from tangent_unit.sim._formal_tag import TagPathError, tag_functions
from ._formal import PLANTED, PRESETS, config_of, fails_on_a_planted_bug, proven_by_induction

FORM = "drawn"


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


@pytest.mark.parametrize("name", PRESETS + ["floor"])
def test_the_tag_rides_on_z(name):
    """The walk of the graph says z = az with N = (0, 0, 1), and so does the bit-exact model
    for every az code (ax, ay random)."""
    config = preset(name)
    assert tag_functions(config)["z"] == (1, 0)
    fmt = config.in_format
    az = np.arange(fmt.min_code, fmt.max_code + 1)
    rng = np.random.default_rng(8)
    a = np.stack([rng.integers(fmt.min_code, fmt.max_code + 1, az.size),
                  rng.integers(fmt.min_code, fmt.max_code + 1, az.size), az], axis=1)
    n = np.tile([0, 0, 1 << fmt.frac_bits], (az.size, 1))
    assert np.array_equal(transform_codes(a, n, config).codes[:, 2], az)


def test_a_z_that_is_not_the_tag_is_refused():
    config = dataclasses.replace(preset("paper"), out_format="s1.12")
    with pytest.raises(TagPathError, match=r"^with N = \(0, 0, 1\) the output z of 'paper' is "
                       r"not az \(z is no exact function of az alone\): the scoreboard's tag "
                       r"does not ride on z$"):
        tag_functions(config)


def test_a_task_names_known_properties(tmp_path):
    with pytest.raises(ValueError, match=r"^unknown property 'holds'; expected one of timing, "
                       r"ii, hold, reset, scoreboard$"):
        formal.prove(preset("paper"), tmp_path, mode="bmc", depth=4, props=["holds"])
    with pytest.raises(ValueError, match=r"^`hold` \(free normal, multipliers cut\) and "
                       r"`scoreboard` \(the tied normal's tag\) need different designs: "
                       r"prove them in two tasks$"):
        formal.prove(preset("paper"), tmp_path, mode="bmc", depth=4,
                     props=["hold", "scoreboard"])


def test_a_probe_the_export_lost_is_named():
    from tangent_unit.sim._formal_wrapper import _expected, wrapper
    config = config_of("paper", "closed")
    with pytest.raises(ValueError, match=r"^the exported Verilog has no unit\.in_flight: the "
                       r"formal probes follow the builder's names \(sim/_formal_wrapper\.py\)$"):
        wrapper(config, stream_reference(config), "", ["timing"])
    with pytest.raises(ValueError, match=r"^tag function 3 \* tag \+ 0 is not a shift$"):
        _expected(3, 0, 16)
