"""The source mutants of the datapath's Python (sim/source_mutants.py), their runner
(sim/mutation_runner.py, ``tangent-unit mutate``) and the table of their run in
docs/verification.md."""

import ast
import json
import shutil
from pathlib import Path
import subprocess

import pytest

import tangent_unit

from tangent_unit.models.errors import ToolError
from tangent_unit.sim.mutation_runner import (SELECTION, _ordered, merge_report,
                                              render_markdown, run_mutants, run_tests, score,
                                              source_files, stale_mutants,
                                              with_report)
from tangent_unit._layout import SUBPACKAGES
from tangent_unit.sim import mutation_runner as runner
from tangent_unit.sim.source_mutants import (KINDS, MUTANTS, NotApplicable, SourceMutant, mutant,
                                             mutated_text)
from tangent_unit.cli import main

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "verification.md"
REPORT = ROOT / "docs" / "mutants.json"
STALE = ("docs/mutants.json is stale: run `tangent-unit mutate --json docs/mutants.json`, then "
         "`python docs/regenerate.py --skip-fpga`")


def test_the_table_covers_the_datapath_code():
    """At least 25 mutants, one name each, across the RTL arithmetic and builder, the ROM
    generator, the model's shared pieces and the flags, of every kind the table names."""
    assert len(MUTANTS) >= 25
    assert len({m.id for m in MUTANTS}) == len(MUTANTS)
    assert {m.kind for m in MUTANTS} == set(KINDS)
    assert {"rtl/_arith.py", "rtl/tangent_unit.py", "rtl/_dataflow.py",
            "models/families/formula9/rom.py", "models/families/ny/key.py",
            "models/families/nxz/key.py", "models/families/ny/rtl.py",
            "models/families/nxz/rtl.py", "models/tables.py", "models/graph.py",
            "models/families/formula9/datapath.py", "models/ops.py", "models/fixed.py",
            "models/flags.py"} == {m.path for m in MUTANTS if not m.tests}
    assert set(m.path for m in MUTANTS) <= set(source_files(ROOT))


def test_every_room_mutant_names_tests_that_exist_for_it():
    """A mutant of the rooms beyond the datapath (sim/mutants/) runs against the tests that
    exist for its bug, not the datapath's selection: each names some, and they are there."""
    from tangent_unit.sim.mutants import TABLES
    import importlib
    for name in TABLES:
        room = importlib.import_module(f"tangent_unit.sim.mutants.{name}")
        assert set(room.KINDS) >= {m.kind for m in room.MUTANTS}, name
        for m in room.MUTANTS:
            assert m.tests, m.id
            for test in m.tests:
                assert (ROOT / test.split("::")[0]).exists(), (m.id, test)


def test_a_mutant_runs_its_own_tests_unless_told_otherwise():
    from tangent_unit.sim.mutation_runner import tests_of
    own = SourceMutant("x", "scenes/texture.py", "a", "b", "sign", "f",
                       tests=("tests/scenes/test_texture.py",))
    assert tests_of(own) == ("tests/scenes/test_texture.py",)
    assert tests_of(own, ("tests/models",), own=False) == ("tests/models",)
    plain = SourceMutant("y", "rtl/_arith.py", "a", "b", "sign", "f")
    assert tests_of(plain) == tuple(_ordered(SELECTION, "rtl/_arith.py"))


@pytest.mark.parametrize("m", MUTANTS, ids=lambda m: m.id)
def test_each_mutant_is_one_change_that_still_parses(m):
    """The old text is in its file exactly once (the table cannot rot into a mutant that plants
    nothing), and the mutated file differs and is still Python: a fault in what the code
    computes, not a syntax error."""
    text = (ROOT / m.path).read_text(encoding="utf-8")
    mutated = mutated_text(m, ROOT)
    assert mutated != text and m.new in mutated
    ast.parse(mutated, m.path)


def test_a_mutant_whose_text_is_gone_or_repeated_is_refused(tmp_path):
    (tmp_path / "f.py").write_text("a = 1\nb = a + a\n")
    gone = SourceMutant("gone", "f.py", "c = 1", "c = 2", "sign", "nothing")
    with pytest.raises(NotApplicable, match=r"^mutant 'gone': its old text is 0 times in f\.py, "
                                            r"expected once: 'c = 1'$"):
        mutated_text(gone, tmp_path)
    once = SourceMutant("once", "f.py", "a + a", "a - a", "sign", "x")
    assert mutated_text(once, tmp_path) == "a = 1\nb = a - a\n"
    with pytest.raises(NotApplicable, match=r"^mutant 'thrice': its old text is 3 times in "
                                            r"f\.py, expected once: 'a'$"):
        mutated_text(SourceMutant("thrice", "f.py", "a", "c", "sign", "x"), tmp_path)
    with pytest.raises(ValueError, match=r"^unknown mutant 'nope'; expected one of "
                                         r"fixed-max-code, "):
        mutant("nope")


def test_the_tests_of_the_mutated_room_run_first():
    """A model mutant meets the model's own tests first (so the killing test named is one of
    the model against the reference, not against the RTL); an RTL mutant meets them last."""
    assert _ordered(SELECTION, "models/families/formula9/rom.py")[0] == "tests/models"
    assert _ordered(SELECTION, "rtl/_arith.py") == ["tests/rtl/test_tangent_unit.py",
                                                    "tests/sim/test_unit_sim.py",
                                                    "tests/models"]


def test_score_counts_survivors_shown_equivalent_apart():
    runs = [{"id": "fixed-max-code", "status": "killed"}, {"id": "xn-sign", "status": "timeout"},
            {"id": "yn-sign", "status": "survived"}]
    assert score(runs) == {"mutants": 3, "killed": 2, "equivalent": 0, "survived": ["yn-sign"],
                           "percent": 66.7}


def test_the_runner_says_killed_and_survived(tmp_path, capsys):
    """End to end through the command line, on a small selection: the unmutated copy passes;
    the bad largest code of every format is killed by the format test; the RTL's saturation
    flag at the largest code survives the format test (it cannot see the RTL), and a survivor
    fails the command."""
    out = tmp_path / "report.json"
    status = main(["mutate", "--only", "fixed-max-code", "--only", "rtl-sat-high-bound",
                   "--tests", "tests/models/test_fixed.py", "--json", str(out)])
    captured = capsys.readouterr()
    assert status == 1
    assert captured.err.strip().splitlines()[-1] == \
        "tangent-unit mutate: error: 1 mutant survived: rtl-sat-high-bound"
    report = json.loads(out.read_text())
    assert report["unmutated"]["status"] == "passed"
    assert report["selection"] == ["tests/models/test_fixed.py"]
    verdicts = {r["id"]: (r["status"], r["killer"]) for r in report["mutants"]}
    assert verdicts == {
        "fixed-max-code": ("killed", "tests/models/test_fixed.py::test_parse_and_properties"),
        "rtl-sat-high-bound": ("survived", "")}
    assert captured.out == render_markdown(report)
    assert "(unmutated tree): passed" in captured.err


def _tree(root, test):
    """A small checkout whose one test is ``test``."""
    for package in (*SUBPACKAGES, "tangent_unit", "tests"):
        (root / package).mkdir(parents=True)
        (root / package / "__init__.py").write_text("")
    # The layout finder, which makes tangent_unit.models the checkout's models/.
    for name in ("__init__.py", "_layout.py"):
        shutil.copy(Path(tangent_unit.__file__).parent / name, root / "tangent_unit" / name)
    (root / "tests" / "test_one.py").write_text(test)
    subprocess.run(["git", "init", "-q", str(root)], check=True)


def test_an_unmutated_tree_that_fails_its_tests_stops_the_run(tmp_path):
    """Otherwise every mutant would be reported killed by a test that fails anyway."""
    _tree(tmp_path, "def test_fails():\n    assert False\n")
    with pytest.raises(ToolError, match=r"^the unmutated tree fails the selection \(killed: "
                                        r"tests/test_one\.py::test_fails\); fix that before "
                                        r"running mutants$"):
        run_mutants([], root=tmp_path, selection=("tests/test_one.py",))


def test_a_copy_that_imports_another_checkout_stops_the_run(tmp_path):
    """The copy must test its own (mutated) code, not an installed one."""
    _tree(tmp_path, "def test_passes():\n    pass\n")
    (tmp_path / "rtl" / "__init__.py").unlink()     # rtl then comes from elsewhere, or not at all
    with pytest.raises(ToolError, match=r"^the copied tree at .* does not import its own "
                                        r"packages: "):
        run_mutants([], root=tmp_path, selection=("tests/test_one.py",))


def _running(pid):
    try:
        with open(f"/proc/{pid}/stat") as file:
            return file.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except FileNotFoundError:
        return False


def test_a_run_past_its_timeout_ends_with_everything_it_started(tmp_path):
    """A hanging mutant is a timeout, and the tools its tests started do not outlive it."""
    _tree(tmp_path, "import subprocess, time\n"
                    "def test_hangs():\n"
                    "    child = subprocess.Popen(['sleep', '300'])\n"
                    "    open('child.pid', 'w').write(str(child.pid))\n"
                    "    time.sleep(300)\n")
    outcome = run_tests(tmp_path, ("tests/test_one.py",), timeout=5)
    assert (outcome.status, outcome.killer) == ("timeout", "no result after 5 s")
    assert outcome.seconds < 60
    assert not _running(int((tmp_path / "child.pid").read_text()))


def test_a_selection_the_tree_lacks_is_refused(tmp_path):
    _tree(tmp_path, "def test_passes():\n    pass\n")
    with pytest.raises(ToolError, match=r"^the test selection names tests/nothing\.py, which "):
        run_mutants([], root=tmp_path, selection=("tests/nothing.py",))


def test_usage_errors(capsys):
    from tests.tangent_unit._cli import usage_error
    assert usage_error(["mutate", "--only", "nope"], capsys) == (
        "tangent-unit mutate: error: argument --only: unknown mutant 'nope'; `tangent-unit "
        "mutate --list` lists them")
    assert usage_error(["mutate", "--timeout", "0"], capsys) == (
        "tangent-unit mutate: error: --timeout must be at least 1 second, not 0")


def test_list(capsys):
    assert main(["mutate", "--list"]) == 0
    rows = [line.split("\t") for line in capsys.readouterr().out.splitlines()]
    assert rows == [[m.id, m.path, m.kind, m.fault] for m in MUTANTS]


def test_the_doc_is_the_report_of_this_table():
    """docs/mutants.json holds a run of every mutant of the table as it is now, and
    docs/verification.md shows that run; every mutant is killed or shown equivalent."""
    report = json.loads(REPORT.read_text(encoding="utf-8"))
    ran = [(r["id"], r["path"], r["old"], r["new"]) for r in report["mutants"]]
    assert ran == [(m.id, m.path, m.old, m.new) for m in MUTANTS], STALE
    text = DOC.read_text(encoding="utf-8")
    assert with_report(text, report) == text, STALE
    assert score(report["mutants"])["survived"] == []
    assert report["unmutated"]["status"] == "passed"


def test_a_killer_whose_parameters_hold_spaces_is_named_whole(tmp_path):
    """pytest's node id of a parametrized test may hold spaces (``[simulate --vectors 0]``);
    the killer named was cut at the first one."""
    _tree(tmp_path, "import pytest\n"
                    "@pytest.mark.parametrize('argv', ['simulate --vectors 0'])\n"
                    "def test_edge(argv):\n"
                    "    assert False\n")
    outcome = run_tests(tmp_path, ("tests/test_one.py",), timeout=60)
    assert (outcome.status, outcome.killer) == (
        "killed", "tests/test_one.py::test_edge[simulate --vectors 0]")


def _report(rows, *, commit="aaaaaaa", date="2026-01-01", unmutated="passed"):
    return {"command": "tangent-unit mutate", "date": date, "commit": commit,
            "versions": {"python": "3", "pytest": "9", "hypothesis": "6", "numpy": "2",
                         "amaranth": "0.5"}, "selection": list(SELECTION),
            "pytest_args": ["-x"], "timeout_s": 1, "unmutated": {"status": unmutated,
                                                                 "seconds": 1.0},
            "mutants": rows}


def _row(m, status="killed"):
    return {"id": m.id, "path": m.path, "kind": m.kind, "fault": m.fault, "old": m.old,
            "new": m.new, "tests": list(runner.tests_of(m)), "status": status, "killer": "t",
            "seconds": 1.0}


def test_an_update_runs_the_mutants_the_report_lacks_and_keeps_the_others(monkeypatch, tmp_path,
                                                                          capsys):
    """``mutate --update``: a mutant added to the table (here: the last one left out of the
    report) or whose change differs (the first, its new text edited) is run; the others keep
    their rows; each row run now carries its own date and commit, and the page says which."""
    import tangent_unit.commands.mutate as command
    first, last = MUTANTS[0], MUTANTS[-1]
    old_rows = [_row(m) for m in MUTANTS[:-1]]
    old_rows[0] = {**old_rows[0], "new": old_rows[0]["new"] + " "}
    path = tmp_path / "mutants.json"
    path.write_text(json.dumps(_report(old_rows)))
    assert [m.id for m in stale_mutants(json.loads(path.read_text()))] == [first.id, last.id]
    ran = []

    def run_mutants(mutants, **kwargs):
        ran.extend(m.id for m in mutants)
        return _report([_row(m) for m in mutants], commit="bbbbbbb", date="2026-02-02")
    monkeypatch.setattr(command, "run_mutants", run_mutants)
    assert main(["mutate", "--update", str(path)]) == 0
    assert ran == [first.id, last.id]
    merged = json.loads(path.read_text())
    assert [r["id"] for r in merged["mutants"]] == [m.id for m in MUTANTS]
    assert merged["commit"] == "aaaaaaa" and stale_mutants(merged) == []
    assert merged["mutants"][0]["commit"] == merged["mutants"][-1]["commit"] == "bbbbbbb"
    assert "commit" not in merged["mutants"][1]
    page = capsys.readouterr().out
    assert (f"`{first.id}`, `{last.id}` on 2026-02-02 (commit bbbbbbb)") in page
    # Nothing stale: nothing runs.
    ran.clear()
    assert main(["mutate", "--update", str(path)]) == 0 and ran == []


def test_an_update_whose_tree_failed_or_lacks_rows_is_refused():
    rows = [_row(m) for m in MUTANTS]
    with pytest.raises(ValueError, match="did not pass"):
        merge_report(_report(rows), _report(rows[:1], unmutated="failed"))
    with pytest.raises(ValueError, match=f"no run of the mutants {MUTANTS[-1].id} as"):
        merge_report(_report(rows[:-1]), _report(rows[:1]))


def test_an_update_of_a_file_that_is_not_a_report_is_one_line(tmp_path, capsys):
    bad = tmp_path / "x.json"
    bad.write_text("[1, 2]")
    assert main(["mutate", "--update", str(bad)]) == 1
    assert capsys.readouterr().err == (f"tangent-unit mutate: error: --update {bad}: not a "
                                       f"report of `tangent-unit mutate --json`\n")
    assert main(["mutate", "--update", str(tmp_path / "none.json")]) == 1
    assert capsys.readouterr().err == (f"tangent-unit mutate: error: --update "
                                       f"{tmp_path / 'none.json'}: No such file or directory\n")
