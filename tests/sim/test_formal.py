"""The stream interface of the exported Verilog of every preset, drawn and timing-closed,
proven with SymbiYosys and z3 (sim/formal.py): by k-induction (unbounded) for the timing,
the II, the hold of the whole stalled payload, the reset flush and the scoreboard of one
symbolic vector; and each property seen to fail on a planted bug in the Verilog text."""

import dataclasses
import functools

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.rtl.export import VERILOG_FILE, export_files
from tangent_unit.sim import formal
from tangent_unit.sim.checks import stream_reference
from tangent_unit.sim._formal_tag import TagPathError, tag_functions
from tangent_unit.sim.mutations import mutate
from ._tools import require

#: Every preset (each runs one of the schedules: accurate the ii2 one with wider formats, nxz
#: the pipelined one with ten multipliers), in both forms. ``floor`` (its six proofs take
#: about 40 s on two cores) is proved by ``python -m docs.generators.formal`` only, for the table in
#: docs/verification.md; its tag walk is checked below.
PRESETS = ["paper", "paper-ii2", "paper-pipelined", "accurate", "nxz"]
FORMS = ["drawn", "closed"]
#: Depth of the bounded runs that must find a planted bug from reset: the stalls, the
#: vectors and (timing-closed) the pipeline and a filled output buffer fit in it.
BMC_DEPTH = {"drawn": 12, "closed": 24}


def _config(name, form):
    return dataclasses.replace(preset(name), timing=form)


@functools.cache
def _verilog(name, form):
    """The exported Verilog, once a session for each configuration."""
    return export_files(_config(name, form))[VERILOG_FILE]


def _prove(name, form, tmp_path, mode, depth, props, verilog=None):
    require(formal.available(), "yowasp-sby with z3")
    result = formal.prove(_config(name, form), tmp_path, mode=mode, depth=depth, props=props,
                          verilog=verilog or _verilog(name, form))
    steps = f", {result.induction_steps}-inductive" if result.induction_steps else ""
    print(f"{name} {form} {mode} depth {depth} {','.join(props)}: {result.status} in "
          f"{result.seconds:.1f} s{steps}")
    return result


@pytest.mark.slow
@pytest.mark.parametrize("props", formal.TASKS, ids="-".join)
@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("name", PRESETS)
def test_proven_by_induction(name, form, props, tmp_path):
    result = _prove(name, form, tmp_path, "prove", formal.INDUCTION_DEPTH, props)
    assert result.passed, result.log


#: (preset, form, mutation, properties): each must FAIL with a counterexample from reset
#: (BMC: an induction that fails without one would only say UNKNOWN).
PLANTED = [
    ("paper", "drawn", "advance-on-ready", ["timing"]),
    ("paper", "drawn", "ignore-schedule", ["ii"]),
    ("paper-ii2", "drawn", "ignore-schedule", ["ii"]),
    ("paper-pipelined", "drawn", "ready-during-reset", ["reset"]),
    ("paper", "drawn", "no-reset", ["reset"]),
    ("paper-ii2", "drawn", "hold-broken", ["hold"]),
    ("paper", "drawn", "hold-broken-x", ["hold"]),
    ("accurate", "drawn", "hold-broken-flags", ["hold"]),
    ("paper", "drawn", "advance-ignores-ready", ["scoreboard"]),
    ("paper-pipelined", "drawn", "advance-ignores-ready", ["scoreboard"]),
    ("nxz", "drawn", "stage-loads-while-stalled", ["scoreboard"]),
    ("paper", "closed", "ignore-credit", ["timing"]),
    ("paper-ii2", "closed", "ignore-schedule", ["ii"]),
    ("paper", "closed", "ready-during-reset", ["reset"]),
    ("paper-pipelined", "closed", "no-reset", ["reset"]),
    ("paper", "closed", "fifo-read-while-stalled", ["hold"]),
    ("paper", "closed", "fifo-overwrite", ["scoreboard"]),
    ("paper-pipelined", "closed", "fifo-reread", ["scoreboard"]),
    # nxz's timing-closed form carries its long delays in memory (Config.delays).
    ("nxz", "closed", "delay-read-late", ["scoreboard"]),
]


@pytest.mark.slow
@pytest.mark.parametrize("name, form, mutation, props", PLANTED)
def test_each_property_fails_on_a_planted_bug(name, form, mutation, props, tmp_path):
    text = mutate(_verilog(name, form), mutation)
    result = _prove(name, form, tmp_path, "bmc", BMC_DEPTH[form], props, verilog=text)
    assert not result.passed and result.status == "FAIL", result.log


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
    config = _config("paper", "closed")
    with pytest.raises(ValueError, match=r"^the exported Verilog has no unit\.in_flight: the "
                       r"formal probes follow the builder's names \(sim/_formal_wrapper\.py\)$"):
        wrapper(config, stream_reference(config), "", ["timing"])
    with pytest.raises(ValueError, match=r"^tag function 3 \* tag \+ 0 is not a shift$"):
        _expected(3, 0, 16)
