"""A new datapath family costs its own folder and its name in the registry: a proof family,
made here from nothing but the interface (a key of an existing family under a name of its
own) and registered at run time, is accepted by the configuration, built, modelled, exported
and simulated by the core with no core file changed, bit for bit as the family it copies.
Two of them: |Ny|'s key beside ``paper`` (uniform index) and h's beside ``nxz`` (segmented,
two products more), so that core code choosing by a family's name (``if r_from == "nxz"``)
would fail one of them."""

import json

import numpy as np
import pytest

from tangent_unit.models.config import Config, preset
from tangent_unit.models.families import FAMILIES, family_of
from tangent_unit.models.families.formula9.family import FORMULA9_STEPS, Formula9Family
from tangent_unit.models.families.nxz.key import NxzKey
from tangent_unit.models.families.ny.key import NyKey
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.rtl.export import JSON_FILE, ROM_FILE, VERILOG_FILE, export_files
from tangent_unit.sim import random_vectors, simulate


class ProofNyKey(NyKey):
    name = "proof-ny"


class ProofHKey(NxzKey):
    name = "proof-h"


#: Each proof family's key and the preset it must equal.
PROOFS = {"proof-ny": (ProofNyKey, "paper"), "proof-h": (ProofHKey, "nxz")}


@pytest.fixture(params=list(PROOFS))
def proof(request, monkeypatch):
    """A proof family in the registry for one test (its entries restored after it), and its
    configuration beside the preset it copies."""
    key, copied = PROOFS[request.param]
    monkeypatch.setattr(FAMILIES, "_entries", dict(FAMILIES))
    # What a folder models/families/proof/__init__.py would hold, and its registry entry:
    FAMILIES.register(key.name, Formula9Family(key(), "a copied key, renamed", FORMULA9_STEPS))
    twin = preset(copied)
    return twin.replace(name="proof", r_from=key.name), twin


def test_the_configuration_accepts_it_and_the_core_asks_it(proof):
    config, _ = proof
    assert family_of(config) is FAMILIES[config.r_from]
    assert Config.from_json(config.to_json()) == config


def test_the_model_is_its_twins(proof):
    config, twin = proof
    a, n, _ = random_vectors(2000, config, seed=9)
    got, want = transform_codes(a, n, config), transform_codes(a, n, twin)
    np.testing.assert_array_equal(got.codes, want.codes)
    np.testing.assert_array_equal(got.flags, want.flags)


@pytest.mark.parametrize("timing", ["drawn", "closed"])
def test_the_export_is_its_twins(proof, timing):
    config, twin = (c.replace(timing=timing) for c in proof)
    got, want = export_files(config), export_files(twin)
    assert got[VERILOG_FILE] == want[VERILOG_FILE] and got[ROM_FILE] == want[ROM_FILE]
    assert json.loads(got[JSON_FILE])["rom"] == json.loads(want[JSON_FILE])["rom"]


@pytest.mark.sim
def test_the_rtl_runs_it(proof):
    config, _ = proof
    a, n, floats = random_vectors(200, config, seed=10)
    result = simulate(a, n, config, floats=floats, p_in=0.2, p_out=0.2, seed=11)
    assert result.ok, result.summary()


def test_without_it_the_name_is_refused():
    with pytest.raises(ValueError, match=r"^`r_from` must be one of 'ny', 'nxz', 'rsqrt', "
                                         r"not 'proof-ny'$"):
        Config(name="proof", r_from="proof-ny")
