"""``tangent-unit demo``, the README's main job: one real run end to end, and a failed run
that leaves the old folder as it was."""

import json
import os
import re

import pytest

import tangent_unit.demo as demo
from tangent_unit.cli import main


@pytest.mark.slow
def test_demo_makes_the_whole_folder(tmp_path, capsys):
    out = tmp_path / "demo"
    assert main(["demo", "-o", str(out)]) == 0
    line = capsys.readouterr().out.strip()
    assert re.fullmatch(r"demo: barrel through paper [\d.]+ dB / worst \d+ levels, accurate "
                        r"[\d.]+ dB / worst \d+ levels; report in .*/report\.html \(\d+ s\)",
                        line), line
    summary = json.loads((out / "summary.json").read_text())
    for name in ("paper", demo.BEST_PRESET):
        assert summary["scenes"][name]["rtl_mismatches"] == 0
    assert summary["waveform"]["mismatches"] == 0
    skip = summary["scenes"]["paper"]["skip"]
    assert skip["available"] and skip["image_unchanged"]
    assert skip["cycles_per_vector"] < skip["cycles_per_vector_without_skip"] == 4.0
    report = (out / "report.html").read_text()
    links = re.findall(r"(?:src|href)=['\"]([^'\"]+)['\"]", report)
    assert len(links) >= 14
    for link in links:
        assert (out / link).is_file(), link
    for name in ("verilog/tangent_unit.v", "verilog/tangent_unit_rom.hex", "pareto.png",
                 "waveform.png", "budget.txt", "stress.txt", "bench.json"):
        assert (out / name).stat().st_size > 0, name
    # Nothing but the folder itself beside it.
    assert [p.name for p in tmp_path.iterdir()] == ["demo"]
    # What it made is what it takes for an earlier output: running it again is allowed (the
    # list missed paper.vcd, so a second run into the same folder was refused).
    assert {p.name for p in out.iterdir()} <= demo.OUTPUT_NAMES
    assert demo.check_target(str(out)) == str(out)


def test_failed_run_leaves_the_old_folder(tmp_path, monkeypatch):
    out = tmp_path / "demo"
    out.mkdir()
    (out / "summary.json").write_text("old")         # an earlier run's

    def fail(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(demo, "_command_output", fail)
    with pytest.raises(KeyboardInterrupt):
        demo.run_demo(str(out))
    assert [p.name for p in tmp_path.iterdir()] == ["demo"]
    assert [p.name for p in out.iterdir()] == ["summary.json"]
    assert (out / "summary.json").read_text() == "old"


def test_html_table_from_markdown():
    html = demo._table(["| a | b \\| c |", "|---|---|", "| `x` | <y> |"])
    assert html == ("<table><tr><th>a</th><th>b | c</th></tr>\n"
                    "<tr><td><code>x</code></td><td>&lt;y&gt;</td></tr></table>")
    # An empty corner cell stays a cell; no stray backtick is left.
    assert demo._table(["|  | 0.5 |", "|---|---|", "| `paper` (5) x` | 1 |"]) == (
        "<table><tr><th></th><th>0.5</th></tr>\n"
        "<tr><td><code>paper</code> (5) x</td><td>1</td></tr></table>")


def _cells(html_text):
    """Per table row of ``html_text``: the texts of its cells (th or td)."""
    from html.parser import HTMLParser

    class Rows(HTMLParser):
        def __init__(self):
            super().__init__()
            self.rows, self.text = [], None

        def handle_starttag(self, tag, attrs):
            if tag == "tr":
                self.rows.append([])
            elif tag in ("th", "td"):
                self.text = ""

        def handle_endtag(self, tag):
            if tag in ("th", "td"):
                self.rows[-1].append(self.text)
                self.text = None

        def handle_data(self, data):
            if self.text is not None:
                self.text += data
    parser = Rows()
    parser.feed(html_text)
    return parser.rows


def test_the_reports_tables_stand_their_titles_over_their_numbers():
    """The report's HTML, not only its data: every row of the benchmark's tables (from the
    committed docs/bench.json) has as many cells as the header, the error table's corner is
    empty and its first title is the first band's (the corner was lost, and every band title
    stood one column left of its numbers)."""
    from pathlib import Path
    from tangent_unit.bench.report import error_table, hardware_table, software_table
    bench = json.loads((Path(__file__).resolve().parents[2] / "docs" / "bench.json")
                       .read_text(encoding="utf-8"))
    for table in (error_table, hardware_table, software_table):
        rows = _cells(demo._table(table(bench)))
        assert len(rows) > 2 and all(len(r) == len(rows[0]) for r in rows), table.__name__
        assert not any("`" in c for r in rows for c in r), table.__name__
    head = _cells(demo._table(error_table(bench)))[0]
    assert head[0] == "" and head[1].startswith(f"|Ny| <= {bench['bands'][0]}: worst")


@pytest.mark.parametrize("given", [".", "", "mine"])
def test_a_folder_with_the_users_files_is_refused_and_kept(given, tmp_path, monkeypatch,
                                                           capsys):
    """``demo -o .`` (or ``-o ""``, the current folder) in a folder with the user's files
    used to replace the whole folder; now it is refused before any work, and nothing moves."""
    monkeypatch.chdir(tmp_path)
    folder = tmp_path if given in (".", "") else tmp_path / given
    folder.mkdir(exist_ok=True)
    (folder / "thesis.tex").write_text("mine")
    monkeypatch.setattr(demo, "_command_output", lambda *a: pytest.fail("work was started"))
    assert main(["demo", "-o", given]) == 1
    assert capsys.readouterr().err.strip() == (
        f"tangent-unit demo: error: output folder {given!r} holds 'thesis.tex', which the demo "
        f"did not make; expected a new folder, an empty one or an earlier demo output (it is "
        f"replaced)")
    assert (folder / "thesis.tex").read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["thesis.tex"] if given in (".", "") else ["mine"])


def test_a_file_is_refused_not_renamed(tmp_path, capsys):
    out = tmp_path / "report"
    out.write_text("mine")
    assert main(["demo", "-o", str(out)]) == 1
    assert capsys.readouterr().err.strip() == (
        f"tangent-unit demo: error: output {str(out)!r} is a file; expected a folder (a new "
        f"one, or an earlier demo output, which is replaced)")
    assert [p.name for p in tmp_path.iterdir()] == ["report"] and out.read_text() == "mine"


def test_an_earlier_output_or_an_empty_folder_is_accepted(tmp_path):
    earlier = tmp_path / "earlier"
    (earlier / "verilog").mkdir(parents=True)
    for name in ("report.html", "summary.json", "bench.json"):
        (earlier / name).write_text("{}")
    (tmp_path / "empty").mkdir()
    assert demo.check_target(str(earlier)) == str(earlier)
    assert demo.check_target(str(tmp_path / "empty")) == str(tmp_path / "empty")
    assert demo.check_target(str(tmp_path / "new")) == str(tmp_path / "new")


def test_an_interrupted_run_leaves_no_parent_it_made_and_a_folder_gets_the_umask(tmp_path,
                                                                                 monkeypatch):
    modes = []

    def stop(argv):
        work = [p for p in (tmp_path / "a" / "b").iterdir() if p.name.startswith(".demo")]
        modes.append(work[0].stat().st_mode & 0o777)
        raise KeyboardInterrupt
    monkeypatch.setattr(demo, "_command_output", stop)
    old = os.umask(0o022)
    try:
        with pytest.raises(KeyboardInterrupt):
            demo.run_demo(str(tmp_path / "a" / "b" / "demo"))
    finally:
        os.umask(old)
    assert modes == [0o755]
    assert list(tmp_path.iterdir()) == []


def test_a_full_disk_names_the_output_not_the_temporary_folder(tmp_path, monkeypatch, capsys):
    import errno

    def full(config, folder):
        raise OSError(errno.ENOSPC, "No space left on device", folder + "/tangent_unit.v")
    monkeypatch.setattr("tangent_unit.rtl.export.write_export", full)
    out = tmp_path / "demo"
    assert main(["demo", "-o", str(out), "-q"]) == 1
    assert capsys.readouterr().err.strip() == (
        f"tangent-unit demo: error: cannot write {str(out)!r}: No space left on device")
    assert list(tmp_path.iterdir()) == []


def test_every_scene_picture_has_its_caption_and_the_heat_map_its_scale():
    """The report's scene pictures carried no captions: which is the classic render, which
    the unit's, what the heat map's shades mean."""
    from tangent_unit.scenes.images import HEAT_LIMIT
    from tangent_unit.scenes.report import FILES
    scene = {"psnr_db": 40.0, "worst_levels": 3, "rtl": {
        "vectors": 10, "mismatches": 0, "tile": {"column": 239, "row": 240, "size": 32}}}
    summary = {"seconds": {"total": 1.0}, "waveform": {"vectors": 1, "cycles": 2,
                                                       "mismatches": 0}}
    bench = json.loads((__import__("pathlib").Path(__file__).resolve().parents[2] / "docs"
                        / "bench.json").read_text(encoding="utf-8"))
    page = demo.render_html(summary, budget="", stress="", bench=bench,
                            scenes={"paper": scene})
    figures = re.findall(r"<figure><img src=\"([^\"]+)\"[^>]*><figcaption>(.*?)</figcaption>"
                         r"</figure>", page)
    assert [src for src, _ in figures] == [f"scene-paper/{n}" for n in
                                           ("classic.png", "model.png", "heat.png",
                                            "rtl-tile.png")]
    for src, caption in figures:
        # The scene folder's numbers (i) to (iv) left out: the report shows four of its five.
        text = re.sub(r"^\([ivx]+\) ", "", FILES[src.split("/")[1]])
        assert caption.startswith(__import__("html").escape(text))
        assert not caption.startswith("(")
    # Every picture as wide as its column (the 64-pixel RTL tile was a thumbnail).
    assert "figure img{width:100%;image-rendering:pixelated}" in page
    assert dict(figures)["scene-paper/rtl-tile.png"].endswith(
        ": the 32 x 32 pixels from row 240, column 239")
    heat = dict(figures)["scene-paper/heat.png"]
    assert "class='scale'" in heat and f"{HEAT_LIMIT}+ levels" in heat


def test_the_heat_maps_scale_is_its_ramp(monkeypatch):
    """The caption said "black 0 to white": the map is a black-red-yellow-white ramp on a dark
    blue background. The report's scale has the ramp's stops, read off heat_map itself."""
    import numpy as np
    import tangent_unit.scenes.images as images
    monkeypatch.setattr(images, "HEAT_LIMIT", 3)        # levels 1, 2, 3 are the stops
    levels = np.array([[0, 1, 2, 3, 0]], dtype=np.uint8)
    covered = np.array([[True] * 4 + [False]])
    ramp = images.heat_map(levels, np.zeros_like(levels), covered)[0].tolist()
    assert ramp == [[0, 0, 0], [255, 0, 0], [255, 255, 0], [255, 255, 255], [0, 0, 48]]
    page = demo.render_html({"seconds": {"total": 1.0}, "waveform": {
        "vectors": 1, "cycles": 2, "mismatches": 0}}, budget="", stress="",
        bench=json.loads((__import__("pathlib").Path(__file__).resolve().parents[2] / "docs"
                          / "bench.json").read_text(encoding="utf-8")), scenes={})
    assert "linear-gradient(to right,#000,#f00 33.3%,#ff0 66.7%,#fff)" in page
    from tangent_unit.scenes.report import FILES
    assert "black-red-yellow-white ramp" in FILES["heat.png"] and "dark blue" in FILES["heat.png"]


def test_the_report_shows_the_stress_suites_verdict():
    """The page's stress section is the suite's verdict, its last line (the first is the
    suite's title, the table's rows sit between), shown whole and escaped."""
    stress = ("stress: paper, errors against float64, unit length within 0.001, error bound "
              "at |Ny| <= 0.9: 4.1e-4\ncase  worst\n----  -----\npole  1e-5\n"
              "verdict: PASS: every unit-input case within the error bound 0.00041 off the "
              "pole (|Ny| <= 0.9) & more\n")
    page = demo.render_html({"seconds": {"total": 1.0}, "waveform": {
        "vectors": 1, "cycles": 2, "mismatches": 0}}, budget="", stress=stress,
        bench=json.loads((__import__("pathlib").Path(__file__).resolve().parents[2] / "docs"
                          / "bench.json").read_text(encoding="utf-8")), scenes={})
    assert ("<h2>6. The stress suite</h2><p>verdict: PASS: every unit-input case within the "
            "error bound 0.00041 off the pole (|Ny| &lt;= 0.9) &amp; more</p>") in page
