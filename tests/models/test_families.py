"""One contract over every datapath family of the registry (models.families.FAMILIES), as
Amaranth tests every FIFO against one contract: the interface is whole; the bit-exact model
equals the family's independent scalar oracle, every bit of every output and the flags; the
analytic bound holds over the measured error against float64; the RTL equals the model
under stalls; the exported ports are the sheet's. A new family is tested by being in the
registry (and giving the oracle its tests need, in :data:`ORACLES`)."""

import json
import re

import numpy as np
import pytest

from tangent_unit.models.config import PRESETS
from tangent_unit.models.errors import UserError
from tangent_unit.models.families import FAMILIES, MEMBERS, DatapathFamily, family_of
from tangent_unit.models.families.classic.bound import classic_bound
from tangent_unit.models.families.classic.config import CLASSIC_PRESETS
from tangent_unit.models.families.classic.model import (classic_codes, classic_errors_of,
                                                        encode_frames, frame_inputs)
from tangent_unit.models.budget import error_bound
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.models.flags import Flag
from tangent_unit.models.reference import closed_form, normalize
from tangent_unit.rtl.export import JSON_FILE, VERILOG_FILE, export_files
from tangent_unit.sim import random_vectors, simulate
from tangent_unit.sim.harness import simulate_classic
from tests.models._classic_scalar import classic_scalar
from tests.models._scalar import scalar_transform

#: Each family's independent scalar oracle: a function of one vector's code tuples (in the
#: model's argument order) and the configuration -> ((x, y, z), flags), written without the
#: graph. ``scalar_transform`` is formula (9)'s and, for ``rsqrt``, the renormalizing one's.
ORACLES = {"ny": scalar_transform, "nxz": scalar_transform, "rsqrt": scalar_transform,
           "classic": classic_scalar}
NAMES = list(FAMILIES)


def _configs(name):
    """The presets of a family, in the registry's order (drawn, not the asset frame: the
    frame's rotation has contracts of its own in tests/models/test_fixed_model.py)."""
    presets = CLASSIC_PRESETS if not FAMILIES[name].r_from else PRESETS
    return [c for c in presets.values() if family_of(c) is FAMILIES[name]
            and getattr(c, "frame", "unit") == "unit" and c.timing == "drawn"]


def _inputs(config, count, seed):
    """Code arrays in the model's argument order, and the floats they round."""
    if not FAMILIES[config.family].takes_frames:
        a, n, floats = random_vectors(count, config, seed=seed)
        return (a, n), floats
    floats = frame_inputs(count, seed=seed)
    return encode_frames(*floats, config), np.concatenate(floats, axis=1)


def _model(config, codes):
    model = classic_codes if FAMILIES[config.family].takes_frames else transform_codes
    return model(*codes, config)


@pytest.mark.parametrize("name", NAMES)
def test_the_interface_is_whole(name):
    family = FAMILIES[name]
    assert isinstance(family, DatapathFamily) and family.name == name
    for member in MEMBERS:
        value = getattr(family, member)
        base = getattr(DatapathFamily, member)
        if callable(base):
            # Every method is the family's own, not the interface's raising default.
            assert getattr(type(family), member) is not base, member
        else:
            assert value is not None, member
    assert isinstance(family.summary, str) and family.summary
    assert set(family.term_help) == set(family.terms) and family.terms
    assert isinstance(family.schedule_steps, dict)


@pytest.mark.parametrize("name", NAMES)
def test_every_family_has_a_preset_and_an_oracle(name):
    assert _configs(name), f"no preset of family {name!r}"
    assert name in ORACLES, f"family {name!r} has no scalar oracle in ORACLES"


def test_an_unknown_family_is_one_line():
    with pytest.raises(UserError, match=r"^unknown datapath family 'rsqr'; expected one of "
                                        r"ny, nxz, rsqrt, classic; did you mean 'rsqrt'\?$"):
        FAMILIES.lookup("rsqr")


@pytest.mark.parametrize("name", NAMES)
def test_the_model_equals_the_family_oracle(name):
    for config in _configs(name):
        codes, _ = _inputs(config, 300, seed=5)
        got = _model(config, codes)
        oracle = ORACLES[name]
        for k in range(len(codes[0])):
            out, flags = oracle(*(c[k] for c in codes), config)
            assert tuple(got.codes[k]) == out and int(got.flags[k]) == flags, (config.name, k)


@pytest.mark.parametrize("name", NAMES)
def test_the_bound_holds_over_the_measured_error(name):
    for config in _configs(name):
        codes, floats = _inputs(config, 20_000, seed=6)
        if not FAMILIES[name].takes_frames:
            got = transform_codes(*codes, config)
            af, nf = floats[:, :3], floats[:, 3:]
            ref = closed_form(af, normalize(nf) if FAMILIES[name].renormalizes else nf)
            error = np.abs(config.out_format.decode(got.codes) - ref).max(axis=1)
            keep = (np.abs(nf[:, 1]) <= 0.9) & ((got.flags & Flag.POLE) == 0)
            bound = error_bound(config, 0.9)
        else:
            error, flags = classic_errors_of(*np.split(floats, 4, axis=1), config)
            keep = np.ones(len(error), dtype=bool)
            bound = classic_bound(config).bound
        assert keep.sum() > 10_000
        assert 0 < error[keep].max() <= bound, config.name


@pytest.mark.sim
@pytest.mark.parametrize("name", NAMES)
def test_the_rtl_equals_the_model_under_stalls(name):
    config = _configs(name)[0]
    codes, floats = _inputs(config, 200, seed=7)
    run = simulate_classic if FAMILIES[name].takes_frames else simulate
    result = run(*codes, config, floats=floats, p_in=0.3, p_out=0.3, seed=8)
    assert result.ok, result.summary()
    assert len(result.codes) == 200


@pytest.mark.parametrize("name", NAMES)
def test_the_exported_ports_are_the_sheets(name):
    config = _configs(name)[0]
    files = export_files(config)
    ports = json.loads(files[JSON_FILE])["ports"]
    declared = {}
    for direction, signed, high, port in re.findall(
            r"^\s*(input|output) (signed )?(?:\[(\d+):0\] )?(\w+);$", files[VERILOG_FILE], re.M):
        declared[port] = {"direction": "in" if direction == "input" else "out",
                          "width": int(high or 0) + 1, "signed": bool(signed)}
    assert {p: {k: v[k] for k in ("direction", "width", "signed")} for p, v in ports.items()} \
        == declared
    inputs = [p[3:] for p, v in ports.items() if v["direction"] == "in" and p.startswith("in_")
              and p != "in_valid"]
    assert inputs[:len(FAMILIES[name].inputs)] == list(FAMILIES[name].inputs)
