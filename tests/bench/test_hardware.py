"""The benchmark's hardware side (bench/hardware.py) on the shipped results."""

from tangent_unit.models.config import preset


def test_a_configuration_is_exported_once_for_every_target(monkeypatch):
    """The key of a shipped result is the exported Verilog's digest: the hardware rows
    elaborated every design once per target only to compute it (issue 23: 28 exports, 18-38%
    of the demo). One export now serves every target."""
    import tangent_unit.bench.hardware as hardware
    import tangent_unit.fpga.flow as flow
    from tangent_unit.fpga.measured import MEASURED_TARGETS
    made = []
    real = hardware.export_files

    def counting(config):
        made.append(config.name)
        return real(config)
    monkeypatch.setattr(hardware, "export_files", counting)
    monkeypatch.setattr(flow, "export_files", counting)
    rows = hardware.hardware(preset("paper-closed"))
    assert list(rows) == list(MEASURED_TARGETS) and len(MEASURED_TARGETS) == 2
    assert made == ["paper-closed"]
    assert rows["ecp5-25k"]["fmax_mhz"] > 100
