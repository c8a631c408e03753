"""The benchmark's tables and pictures, on a small real run's error side and made-up hardware
rows (the real hardware rows are the synth tests' business)."""

import pytest

from tangent_unit.bench.plots import pareto_front, plot_pareto
from tangent_unit.bench.report import error_table, format_report, hardware_table, render_doc
from tangent_unit.bench.run import accuracy_side


def _result():
    side = accuracy_side(presets=("paper", "cheap"), quick=True)

    def entry(name, preset, dsp, fits=True):
        return {"name": name, "preset": preset, "kind": "preset", "rom_bits": 16384,
                "error": side["errors"][preset],
                "dsp": {"t": dsp}, "lut": {"t": 100}, "ff": {"t": 50},
                "fmax_mhz": {"t": 100.0 if fits else None},
                "ratio": {"t": 0.9 if fits else None}, "ii": {"t": 4}, "latency": {"t": 15},
                "ns_per_vector": {"t": 40.0 if fits else None},
                "units_per_chip": {"t": 2 if fits else 0},
                "mvec_per_s_chip": {"t": 50.0 if fits else 0.0}, "fits": {"t": fits},
                "overflow": {"t": None if fits else "10 SB_MAC16 of 8"},
                "model_vectors_per_s": 2e7}
    return {"quick": True, "seed": 0, "bands": ["0.5", "0.9", "0.99", "0.999", "1"],
            "machine": {"cpu": "cpu", "cores": 2, "python": "3", "numpy": "2"},
            "tools": {"yosys": "1"}, "vectors": {"random": 301000},
            "floor": side["floor"], "targets": ["t"],
            "software": {"float64_reference": 1e7, "float32_numpy": 5e7,
                         "float32_error": side["float32_error"]},
            "configs": [entry("paper", "paper", 5), entry("paper-closed", "paper", 5),
                        entry("cheap", "cheap", 10, fits=False)]}


def test_error_table_has_a_row_per_preset_and_floor():
    result = _result()
    lines = error_table(result)
    names = [line.split(" | ")[0].lstrip("| ") for line in lines[2:]]
    assert names == ["`paper`", "`cheap`", "floor, s1.14 inputs (exact, N renormalized)",
                     "formula (9) exact on s1.14 inputs", "float32 NumPy formula (9)"]
    paper = result["configs"][0]["error"]["0.999"]
    assert f"{paper['worst']:.2e} ({paper['p999']:.2e})" in lines[2]
    # float32 divides by zero at the pole: counted, not hidden.
    assert "not finite" in lines[-1].split(" | ")[-1]


def test_hardware_table_says_what_does_not_fit():
    lines = hardware_table(_result())
    assert len(lines) == 2 + 3
    assert "does not fit: 10 SB_MAC16 of 8" in lines[-1]
    assert lines[2].startswith("| `paper` | t | 16384 | 5 | 100 | 50 | 100.0 | 0.90 | 4 | 15 |")


def test_report_and_doc():
    result = _result()
    text = format_report(result)
    assert text.startswith("Benchmark (quick): 301,000 random unit vector pairs")
    assert "| bit-exact model, `paper` | 20.0 M vectors/s |" in text
    doc = render_doc(result, plot="bench.png")
    assert doc.startswith("# Run time against error") and "![error against cost](bench.png)" in doc
    assert doc.endswith(text)


def test_pareto_front():
    assert pareto_front([(3, 1.0), (1, 5.0), (2, 2.0), (2, 3.0), (4, 1.0)]) == [
        (1, 5.0), (2, 2.0), (3, 1.0)]


def test_plot_is_a_png_and_nothing_else_is_left(tmp_path):
    path = tmp_path / "p.png"
    plot_pareto(_result(), str(path))
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["p.png"]


def test_plot_into_a_missing_folder_is_an_error(tmp_path):
    with pytest.raises(OSError):
        plot_pareto(_result(), str(tmp_path / "no" / "p.png"))


def test_growth_tables_and_plot(tmp_path):
    from tangent_unit.bench.plots import plot_growth
    from tangent_unit.bench.report import GOALS, growth_tables

    band = {"worst": 1e-3, "p999": 1e-3, "vectors": 1, "nonfinite": 0}
    error = {k: dict(band) for k in ("0.5", "0.9", "0.99", "0.999", "1")}
    hw = {"fits": True, "dsp": 5, "lut": 300, "fmax_mhz": 120.0, "ns_per_vector": 33.3}
    rows = [{"name": "cheap-w16-r1024", "family": "cheap", "width": 16, "words": 1024,
             "rom_bits": 16384, "error": error, "hardware": hw},
            {"name": "cheap-w18-r1024", "family": "cheap", "width": 18, "words": 1024,
             "rom_bits": 18432, "error": error, "hardware": None}]
    result = {"growth": {"target": "ecp5-25k", "rows": rows,
                         "impossible": [{"name": "paper-w10-r1024", "reason": "too many"}],
                         "floor": {"16": error, "18": error}}}
    lines = growth_tables(result)
    assert lines[2] == ("| cheap | 16 | 1024 | 16384 | 1.00e-03 | 1.00e-03 | 1.00e-03 | "
                        "1.00e-03 | 5 | 300 | 120.0 | 33.30 |")
    assert lines[3].endswith("| - | - | - | - |")
    assert lines[4].startswith("| paper-w10-r1024 | - | - | - | too many |")
    choice = lines[-len(GOALS):]
    assert choice[0] == "| 3e-02 | `cheap-w16-r1024` | 5 | 300 | 1.00e-03 |"
    assert choice[-1] == "| 3e-04 | none measured | - | - | - |"
    plot_growth(result, str(tmp_path / "g.png"))
    assert (tmp_path / "g.png").read_bytes()[:4] == b"\x89PNG"


def test_claim_rows_scale_to_equal_throughput():
    from tangent_unit.bench.report import claim_rows, claim_table

    def band(worst):
        return {k: {"worst": worst} for k in ("0.5", "0.9", "0.99", "0.999", "1")}

    def entry(name, kind, dsp, lut, fmax, ii, worst):
        return {"name": name, "kind": kind, "fits": {"t": True}, "dsp": {"t": dsp},
                "lut": {"t": lut}, "fmax_mhz": {"t": fmax}, "ii": {"t": ii},
                "error": band(worst)}
    result = {"targets": ["t"], "bands": ["0.5", "0.9", "0.99", "0.999", "1"], "configs": [
        entry("classic-closed", "baseline", 16, 500, 130.0, 1, 1e-4),
        entry("good", "preset", 8, 400, 140.0, 1, 1e-4),
        entry("slow", "preset", 5, 100, 130.0, 4, 1e-4),
        entry("coarse", "preset", 8, 400, 140.0, 1, 2e-4)]}
    rows = {r["config"]: r for r in claim_rows(result)}
    assert rows["good"]["units"] == 1 and rows["good"]["meets"]
    assert rows["slow"]["units"] == 4 and rows["slow"]["dsp"] == 20 and not rows["slow"]["meets"]
    assert rows["coarse"]["worse_bands"] == ["0.5", "0.9", "0.99", "0.999"]
    assert not rows["coarse"]["meets"]
    lines = claim_table(result)
    assert lines[2] == ("| t | `good` | 1 | 8 (16) | 0.50 | 400 (500) | 140.0 (130.0) | none "
                        "| yes |")
