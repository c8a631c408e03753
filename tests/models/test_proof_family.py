"""A new datapath family costs its own folder and one registry line: a proof family, made
here from nothing but the interface (the paper's |Ny| key under a name of its own) and
registered at run time, is accepted by the configuration, built, modelled, exported and
simulated by the core with no core file changed, bit for bit as the paper."""

import json

import numpy as np
import pytest

from tangent_unit.models.config import Config, preset
from tangent_unit.models.families import FAMILIES, family_of
from tangent_unit.models.families.formula9.family import FORMULA9_STEPS, Formula9Family
from tangent_unit.models.families.formula9.key import KEYS
from tangent_unit.models.families.ny.key import NyKey
from tangent_unit.models.fixed_model import transform_codes
from tangent_unit.rtl.export import JSON_FILE, ROM_FILE, VERILOG_FILE, export_files
from tangent_unit.sim import random_vectors, simulate


class ProofKey(NyKey):
    """|Ny|, as the paper's key, under the proof family's name."""

    name = "proof"


@pytest.fixture
def proof(monkeypatch):
    """The proof family in the registries for one test (their entries restored after it)."""
    monkeypatch.setattr(KEYS, "_entries", dict(KEYS))
    monkeypatch.setattr(FAMILIES, "_entries", dict(FAMILIES))
    # What a folder models/families/proof/__init__.py would hold, and its registry line:
    FAMILIES.register("proof", Formula9Family(ProofKey(), "the paper's key, renamed",
                                              FORMULA9_STEPS))
    return Config(name="proof", r_from="proof")


def test_the_configuration_accepts_it_and_the_core_asks_it(proof):
    assert family_of(proof) is FAMILIES["proof"]
    assert Config.from_json(proof.to_json()) == proof


def test_the_model_is_the_papers(proof):
    a, n, _ = random_vectors(2000, proof, seed=9)
    got, want = transform_codes(a, n, proof), transform_codes(a, n, preset("paper"))
    np.testing.assert_array_equal(got.codes, want.codes)
    np.testing.assert_array_equal(got.flags, want.flags)


def test_the_export_is_the_papers(proof):
    got, want = export_files(proof), export_files(preset("paper"))
    assert got[VERILOG_FILE] == want[VERILOG_FILE] and got[ROM_FILE] == want[ROM_FILE]
    assert json.loads(got[JSON_FILE])["rom"] == json.loads(want[JSON_FILE])["rom"]


@pytest.mark.sim
def test_the_rtl_runs_it(proof):
    a, n, floats = random_vectors(200, proof, seed=10)
    result = simulate(a, n, proof, floats=floats, p_in=0.2, p_out=0.2, seed=11)
    assert result.ok, result.summary()


def test_without_it_the_name_is_refused():
    with pytest.raises(ValueError, match=r"^`r_from` must be one of 'ny', 'nxz', 'rsqrt', "
                                         r"not 'proof'$"):
        Config(name="proof", r_from="proof")
