"""The unit as the flow synthesizes it, gate by gate under Icarus, against the model: the
DSP packing and the synthesis scripts' changes are checked on the netlist itself."""

import pytest

from tangent_unit.fpga.netlist import NETLIST_FILE, run_netlist
from tangent_unit.models.config import preset
from tangent_unit.sim import icarus, random_vectors
from tests.fpga.runs import needs_tools

pytestmark = [*needs_tools, pytest.mark.skipif(not icarus.available(),
                                               reason="Icarus Verilog is not installed")]

VECTORS = 1500
STALLS = {"p_in": 0.3, "p_out": 0.3, "mean_stall": 8, "seed": 3}


def _closed(name):
    return preset(name).replace(name=f"{name}-closed", timing="closed")


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    """``paper-closed`` synthesized for the UP5K and simulated gate by gate: ``(run, the
    netlist's path)``, the netlist kept for the planted fault below."""
    config = _closed("paper")
    folder = tmp_path_factory.mktemp("paper-netlist")
    a, n, _ = random_vectors(VECTORS, config, seed=11)
    run = run_netlist(config, "ice40-up5k", a, n, folder, **STALLS)
    return run, folder / "synth" / NETLIST_FILE


def _bit_exact(run):
    assert run.result.mismatches == ()
    assert len(run.result.codes) == VECTORS


def test_the_synthesized_timing_closed_paper_unit_is_bit_exact(paper_run):
    # The R x D multiplier: an s17 operand split.
    _bit_exact(paper_run[0])


def test_the_synthesized_timing_closed_accurate_unit_is_bit_exact(tmp_path):
    # s18 and u17 operands split (the u17 an unsigned operand of a signed product), a
    # segmented ROM in BRAM.
    config = _closed("accurate")
    a, n, _ = random_vectors(VECTORS, config, seed=11)
    _bit_exact(run_netlist(config, "ice40-up5k", a, n, tmp_path, **STALLS))


def _product_register_dropped(netlist):
    """The first SB_MAC16 that holds its product in its pipeline registers loses them (the
    product comes a cycle early): a fault of the DSP packing."""
    for module in netlist["modules"].values():
        for cell in module["cells"].values():
            p = cell["parameters"]
            if cell["type"] == "SB_MAC16" and int(p["PIPELINE_16x16_MULT_REG1"], 2):
                for key in ("PIPELINE_16x16_MULT_REG1", "TOP_8x8_MULT_REG",
                            "BOT_8x8_MULT_REG"):
                    p[key] = "0" * len(p[key])
                return
    raise AssertionError("no SB_MAC16 holds its product in its registers")


def test_a_dsp_block_without_its_product_register_is_caught(paper_run, tmp_path):
    config = _closed("paper")
    a, n, _ = random_vectors(300, config, seed=12)
    run = run_netlist(config, "ice40-up5k", a, n, tmp_path, mutate=_product_register_dropped,
                      netlist=paper_run[1], **STALLS)
    assert run.result.mismatches


def test_a_target_without_models_is_refused(tmp_path):
    with pytest.raises(ValueError, match=r"^target 'ecp5-25k' cannot be simulated gate by "
                                         r"gate: Yosys has no simulation model of its "
                                         r"MULT18X18D; expected one of ice40-up5k$"):
        run_netlist(_closed("paper"), "ecp5-25k", [], [], tmp_path)


def _constant_defaults_dropped(netlist):
    """Every primitive input the netlist ties to the very constant its model defaults to is
    left unconnected (as a netlist of another tool may leave it)."""
    from tangent_unit.fpga.families import FPGA_FAMILIES
    from tangent_unit.fpga.netlist import _read_models
    _, defaults = _read_models(FPGA_FAMILIES["ice40"])
    dropped = 0
    for module in netlist["modules"].values():
        for cell in module.get("cells", {}).values():
            for port, bits in defaults.get(cell["type"], {}).items():
                if cell["connections"].get(port) == bits:
                    del cell["connections"][port]
                    dropped += 1
    assert dropped > 0


def test_an_unconnected_primitive_input_reads_its_models_default(paper_run, tmp_path):
    """Icarus cannot read the models' port defaults: the gate-level netlist ties them
    itself, so a unit whose constant inputs are left unconnected is still bit-exact."""
    config = _closed("paper")
    a, n, _ = random_vectors(300, config, seed=13)
    run = run_netlist(config, "ice40-up5k", a, n, tmp_path, mutate=_constant_defaults_dropped,
                      netlist=paper_run[1], **STALLS)
    assert run.result.mismatches == ()
