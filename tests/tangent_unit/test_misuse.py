"""Misuse of the command line, as one table (issue 20's sweep): each case is a command with
its input, the exit code and the message's exact line it must give (one ``error:`` line, no
traceback). Every case here gave a traceback or a wrong result before its fix."""

import json

import pytest

from tangent_unit.cli import main


def _paper(tmp_path, **changes):
    """A configuration file of ``paper`` with ``changes``."""
    from tangent_unit.models.config import preset
    data = {**preset("paper").to_dict(), **changes}
    path = tmp_path / "mine.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return str(path)


def _bytes(tmp_path, data, name="mine.json"):
    path = tmp_path / name
    path.write_bytes(data)
    return str(path)


def _gltf(tmp_path, edit):
    """A small glTF asset (the quad of tests/scenes/test_gltf.py) with ``edit`` made to it."""
    from tests.scenes.test_gltf import _glb, _quad
    asset = _quad()
    edit(asset)
    return _glb(tmp_path, asset)


def _nan_position(asset):
    import math
    import struct
    accessor = asset.doc["accessors"][asset.prim["attributes"]["POSITION"]]
    view = asset.doc["bufferViews"][accessor["bufferView"]]
    start = view["byteOffset"] + 2 * (view["byteLength"] // 4)
    asset.blob[start:start + 4] = struct.pack("<f", math.nan)


def _degenerate(asset):
    from tests.scenes.test_gltf import _quad
    quad = _quad(indices=[[0, 0, 1], [2, 3, 3]])
    asset.doc, asset.blob = quad.doc, quad.blob


#: glTF files as a new user's exporter might write them: one error line each, exit 1.
GLTF = [
    ("gltf-degenerate", _degenerate,
     "no triangle is left to draw: every triangle of mesh 0 primitive 0 has zero area"),
    ("gltf-nan-position", _nan_position,
     "mesh 0 primitive 0 POSITION has a non-finite value at vertex 2"),
    ("gltf-zero-scale", lambda a: a.doc["nodes"][0].update(scale=[1, 0, 1]),
     "node 0's scale [1.0, 0.0, 1.0] is singular (a zero), so its normals cannot be "
     "transformed"),
    ("gltf-matrix-of-12", lambda a: a.doc["nodes"][0].update(matrix=[1.0] * 12),
     "node 0's matrix must be 16 finite numbers, not [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, "
     "1.0, 1.0, 1.0, 1.0]"),
    ("gltf-scene-index", lambda a: a.doc.update(scene=3),
     "the default scene: scene 3 does not exist"),
    ("gltf-node-index", lambda a: a.doc["scenes"][0].update(nodes=[5]),
     "scene 0: node 5 does not exist"),
    ("gltf-node-cycle", lambda a: a.doc.update(nodes=[{"children": [1]},
                                                      {"children": [0], "mesh": 0}]),
     "the nodes form a cycle: node 0 -> node 1 -> node 0 (each a child of the one before)"),
]


def _user_files(tmp):
    """A folder of the user's own files, which ``demo -o`` must not touch."""
    (tmp / "mine.txt").write_text("the user's\n", encoding="utf-8")
    return str(tmp)


def _classic_file(tmp):
    from tangent_unit.models.families.classic.config import classic_preset
    path = tmp / "classic.json"
    path.write_text(classic_preset("classic").to_json(), encoding="utf-8")
    return str(path)


def _bad_texture(tmp):
    from tests.scenes.test_gltf import _png
    return _gltf(tmp, lambda a: a.doc.update(images=[
        {"bufferView": a.view(_png()[:35]), "mimeType": "image/png"}]))


_DEMO_REFUSES = ("which the demo did not make; expected a new folder, an empty one or an "
                 "earlier demo output (it is replaced)")
_CLASSIC_NAMES = "(classic, classic-closed, classic-table)"

#: (id, argv with {file} for the case's file, the file's maker, exit code, stderr's last line:
#: None where the command must succeed and write nothing on stderr).
CASES = [
    ("demo-into-the-users-folder", ["demo", "-o", "."], _user_files, 1,
     f"tangent-unit demo: error: output folder '.' holds 'mine.txt', {_DEMO_REFUSES}"),
    ("demo-into-an-empty-name", ["demo", "-o", ""], _user_files, 1,
     f"tangent-unit demo: error: output folder '' holds 'mine.txt', {_DEMO_REFUSES}"),
    ("demo-into-a-file", ["demo", "-o", "{file}"],
     lambda tmp: _bytes(tmp, b"mine", "out"), 1,
     "tangent-unit demo: error: output '{file}' is a file; expected a folder (a new one, or "
     "an earlier demo output, which is replaced)"),
    ("config-version-true", ["config", "--config", "{file}"],
     lambda tmp: _paper(tmp, version=True), 1,
     "tangent-unit config: error: {file}: configuration `version` must be an integer from 1 "
     "to 6, not True"),
    ("config-version-1-with-newer-fields", ["config", "--config", "{file}"],
     lambda tmp: _paper(tmp, version=1), 1,
     "tangent-unit config: error: {file}: a configuration of `version` 1 cannot give "
     "'r_from', added in version 2; a file with it says `version` 6"),
    ("config-of-the-baseline-kind", ["config", "--config", "{file}"], _classic_file, 1,
     "tangent-unit config: error: {file}: a configuration of the classic baseline (`kind` "
     "'classic'), which this command does not run (only the unit's own datapaths); "
     "`tangent-unit baseline`, `verilog`, `simulate` and `synth` take the baseline's, by "
     f"name {_CLASSIC_NAMES}"),
    ("verilog-baseline-from-a-file", ["verilog", "--config", "{file}", "-o", "out"],
     _classic_file, 1,
     "tangent-unit verilog: error: {file}: a configuration of the classic baseline (`kind` "
     f"'classic'), which is taken by its name {_CLASSIC_NAMES}, not from a file"),
    ("baseline-of-the-units-kind", ["baseline", "--config", "{file}"],
     lambda tmp: _paper(tmp), 1,
     "tangent-unit baseline: error: {file}: a configuration of the unit's own datapath; this "
     f"command takes the classic baseline's only, by name {_CLASSIC_NAMES}"),
    ("scene-missing-gltf", ["scene", "--scene", "{file}", "-o", "out"],
     lambda tmp: str(tmp / "none.gltf"), 1,
     "tangent-unit scene: error: cannot read scene file '{file}': No such file or directory"),
    ("scene-undecodable-texture", ["scene", "--scene", "{file}", "--size", "32", "-o", "out"],
     _bad_texture, 1,
     "tangent-unit scene: error: {file}: normal texture: image 0 cannot be decoded (its PNG "
     "or JPEG header is broken)"),
] + [
    # budget with run-time skip raised a TypeError (models/opcount.py) on every schedule: it
    # measures Figure 2's, and refuses in one line the ones where skip gains nothing.
    (f"budget-skip-facing-{name}", ["budget", "--config", "{file}", "--random", "1000",
                                    "--quiet"],
     lambda tmp, changes=changes: _paper(tmp, skip="facing", **changes), code,
     line and f"tangent-unit budget: error: {{file}}: `skip` 'facing' gains nothing on "
              f"schedule {line}, and the next may enter no sooner than the initiation "
              f"interval {ii} after it")
    for name, changes, code, line, ii in (
        ("figure2", {}, 0, None, 4),
        ("ii2", {"schedule": "ii2"}, 1,
         "'ii2' as drawn: a vector decides its short path in cycle 1", 2),
        ("closed", {"timing": "closed"}, 1,
         "'figure2' timing-closed: a vector decides its short path in cycle 4", 4))
] + [
    ("simulate-negative-seed", ["simulate", "--seed", "-5"], None, 2,
     "tangent-unit simulate: error: argument --seed: must be a non-negative integer, not '-5'"),
    ("budget-word-seed", ["budget", "--seed", "x"], None, 2,
     "tangent-unit budget: error: argument --seed: must be a non-negative integer, not 'x'"),
    ("config-not-utf8", ["config", "--config", "{file}"],
     lambda tmp: _bytes(tmp, b"\xff\xfe{}"), 1,
     "tangent-unit config: error: cannot read configuration file '{file}': not UTF-8 text "
     "(byte 0xff at offset 0)"),
    ("config-nested-deep", ["config", "--config", "{file}"],
     lambda tmp: _bytes(tmp, b"[" * 100_000 + b"]" * 100_000), 1,
     "tangent-unit config: error: {file}: a configuration must be one JSON object of fields, "
     "not values nested deeper than the JSON reader goes"),
    ("in-format-without-one", ["budget", "--config", "{file}"],
     lambda tmp: _paper(tmp, in_format="s-3.14"), 1,
     "tangent-unit budget: error: {file}: `in_format` must hold +1.0 (a unit vector's "
     "component: at least one integer bit), not s-3.14"),
    ("verilog-output-is-a-file", ["verilog", "-o", "{file}"],
     lambda tmp: _bytes(tmp, b"mine", "out"), 1,
     "tangent-unit verilog: error: cannot write '{file}': it is a file, not a folder"),
    ("scene-output-is-a-file", ["scene", "--scene", "sphere", "--size", "32", "-o", "{file}"],
     lambda tmp: _bytes(tmp, b"mine", "out"), 1,
     "tangent-unit scene: error: cannot write '{file}': it is a file, not a folder"),
    ("scene-output-under-a-file", ["scene", "--scene", "sphere", "--size", "32", "-o",
                                   "{file}/pictures"],
     lambda tmp: _bytes(tmp, b"mine", "out"), 1,
     "tangent-unit scene: error: cannot write '{file}/pictures': '{file}' is a file, not a "
     "folder"),
    ("bench-json-in-a-missing-folder", ["bench", "--quick", "--json", "{file}/b.json"],
     lambda tmp: str(tmp / "nowhere"), 1,
     "tangent-unit bench: error: cannot write '{file}/b.json': No such file or directory"),
    ("mutate-json-in-a-missing-folder", ["mutate", "--only", "fixed-max-code", "--json",
                                         "{file}/m.json"],
     lambda tmp: str(tmp / "nowhere"), 1,
     "tangent-unit mutate: error: cannot write '{file}/m.json': No such file or directory"),
    ("fit-output-is-a-folder", ["fit", "--scene", "sphere", "-o", "{file}"],
     lambda tmp: (tmp / "out.json").mkdir() or str(tmp / "out.json"), 1,
     "tangent-unit fit: error: cannot write '{file}': Is a directory"),
] + [
    (name, ["scene", "--scene", "{file}", "--size", "32", "-o", "out"],
     lambda tmp, edit=edit: _gltf(tmp, edit), 1, f"tangent-unit scene: error: {{file}}: {line}")
    for name, edit, line in GLTF
] + [
    (f"{command}-skip-on-pipelined", [command, "--config", "{file}", *extra],
     lambda tmp: _paper(tmp, skip="facing", schedule="pipelined", multipliers=8), 1,
     f"tangent-unit {command}: error: {{file}}: `skip` 'facing' gains nothing on schedule "
     f"'pipelined' as drawn: a vector decides its short path in cycle 1, and the next may "
     f"enter no sooner than the initiation interval 1 after it")
    for command, extra in (("config", []), ("verilog", ["-o", "out-v"]),
                           ("simulate", ["--vectors", "10"]))
]


#: Cases refused before any work: the work they must not reach (module, name).
BEFORE_WORK = {
    "demo-into-the-users-folder": ("tangent_unit.demo", "_make_parents"),
    "demo-into-an-empty-name": ("tangent_unit.demo", "_make_parents"),
    "demo-into-a-file": ("tangent_unit.demo", "_make_parents"),
    "bench-json-in-a-missing-folder": ("tangent_unit.commands.bench", "run_bench"),
    "fit-output-is-a-folder": ("tangent_unit.commands.fit", "fit_scene"),
    "mutate-json-in-a-missing-folder": ("tangent_unit.commands.mutate", "run_mutants"),
    "scene-output-is-a-file": ("tangent_unit.commands.scene", "write_scene"),
    "scene-output-under-a-file": ("tangent_unit.commands.scene", "write_scene"),
}


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_misuse(case, tmp_path, monkeypatch, capsys):
    name, argv, make, code, line = case
    monkeypatch.chdir(tmp_path)
    if name in BEFORE_WORK:
        module, attr = BEFORE_WORK[name]
        monkeypatch.setattr(f"{module}.{attr}", lambda *a, **k: pytest.fail("work started"))
    file = make(tmp_path) if make else ""
    try:
        status = main([a.format(file=file) for a in argv])
    except SystemExit as done:          # argparse's usage errors
        status = done.code
    assert status == code
    err = capsys.readouterr().err
    assert "Traceback" not in err
    if line is None:
        assert err == ""
    else:
        assert err.strip().splitlines()[-1] == line.format(file=file)
    if make is _user_files:
        assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.txt"]


def test_a_bound_that_does_not_hold_fails_the_budget(monkeypatch, capsys):
    """``budget`` printed "ratio 904.959" and exited 0 on a configuration its bound did not
    cover; a measured error above the bound is now a failed run (planted here: the table's
    worst band measured above its bound)."""
    import tangent_unit.commands.budget as command
    real = command.budget_table

    def broken(config, bands, **kwargs):
        rows, pole = real(config, bands, **kwargs)
        rows[1] = {**rows[1], "measured": rows[1]["bound"] * 2, "ratio": 2.0}
        return rows, pole
    monkeypatch.setattr(command, "budget_table", broken)
    assert main(["budget", "--random", "1000", "--quiet"]) == 1
    lines = capsys.readouterr()
    assert lines.err.strip().splitlines()[-1].startswith(
        "tangent-unit budget: error: the error bound of paper does not hold in 1 of 4 bands: "
        "|Ny| <= 0.9 measured ")
    assert "ratio 2.000" in lines.err and "error budget of paper" in lines.out


def test_a_small_picture_gets_a_tile_it_holds(tmp_path, monkeypatch):
    """``scene --size 32`` failed on the default --rtl-tile (64), which the user never gave;
    the default is now at most the picture."""
    import tangent_unit.commands.scene as command
    seen = {}

    def write_scene(scene, config, output, *, size, tile, **kwargs):
        seen.update(size=size, tile=tile)
        raise SystemExit(0)
    monkeypatch.setattr(command, "write_scene", write_scene)
    with pytest.raises(SystemExit):
        main(["scene", "--scene", "sphere", "--size", "32", "-o", str(tmp_path / "s")])
    assert seen == {"size": 32, "tile": 32}


def test_baseline_help_lists_only_what_it_takes(capsys):
    """``baseline --help`` listed every preset, then refused all but the baseline's."""
    with pytest.raises(SystemExit):
        main(["baseline", "--help"])
    import re
    # The help's lines joined again (argparse may break a name after its hyphen).
    out = re.sub(r"-\s+", "-", " ".join(capsys.readouterr().out.split()))
    assert "a baseline configuration (classic, classic-closed, classic-table)" in out
    assert "paper" not in out and "floor" not in out


def test_mutate_list_writes_its_json(tmp_path, capsys):
    """``mutate --list --json FILE`` ignored --json."""
    from tangent_unit.sim.source_mutants import MUTANTS
    out = tmp_path / "list.json"
    assert main(["mutate", "--list", "--json", str(out)]) == 0
    listed = json.loads(out.read_text(encoding="utf-8"))
    assert [m["id"] for m in listed] == [m.id for m in MUTANTS]
    assert listed[0] == {"id": MUTANTS[0].id, "path": MUTANTS[0].path, "kind": MUTANTS[0].kind,
                         "fault": MUTANTS[0].fault}
    assert len(capsys.readouterr().out.splitlines()) == len(MUTANTS)


#: One rule for exit codes: a name that no registry holds is a usage error (2), whichever
#: command reads it and whatever it names; a file that cannot be read is bad input (1).
NAMES = [
    (["scene", "--scene", "barell", "-o", "out"], "unknown scene 'barell'"),
    (["fit", "--scene", "barell"], "unknown scene 'barell'"),
    (["config", "--config", "papr"], "unknown configuration 'papr'"),
    (["verilog", "--config", "papr", "-o", "out"], "unknown configuration 'papr'"),
    (["synth", "--target", "up6k"], "unknown target 'up6k'"),
    (["board", "--board", "icebraker", "-o", "out"], "unknown board 'icebraker'"),
]


@pytest.mark.parametrize("argv, start", NAMES, ids=[" ".join(a[:2]) for a, _ in NAMES])
def test_an_unknown_name_is_a_usage_error_in_every_command(argv, start, tmp_path, monkeypatch,
                                                          capsys):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as done:
        main(argv)
    assert done.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: ") and f"error: {start}" in err.splitlines()[-1]


def test_a_missing_scene_file_is_bad_input(tmp_path, capsys):
    assert main(["scene", "--scene", str(tmp_path / "none.glb"), "-o", str(tmp_path / "o")]) == 1
    assert capsys.readouterr().err.strip() == (
        f"tangent-unit scene: error: cannot read scene file {str(tmp_path / 'none.glb')!r}: "
        f"No such file or directory")


def test_a_configuration_name_with_a_slash_makes_a_work_folder(tmp_path, monkeypatch):
    """A configuration called ``my/unit`` broke ``synth --no-cache`` (and ``board``) with an
    internal temporary path: the name was a part of the work folder's name."""
    import tempfile
    from tangent_unit.fpga import flow
    from tangent_unit.models.config import preset
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))

    def stop(*args, **kwargs):
        raise KeyboardInterrupt         # the work folder was made: the tools would run now
    monkeypatch.setattr(flow, "_measure", stop)
    with pytest.raises(KeyboardInterrupt):
        flow.synthesize(preset("paper").replace(name="my/unit"), "ice40-up5k", cache=False)
    assert list(tmp_path.iterdir()) == []           # and it is gone again


@pytest.mark.parametrize("saving, words", [
    (0.12, "12% smaller than"), (-0.25, "25% larger than"), (0.001, "the same size as")])
def test_fit_says_a_saving_in_words(saving, words):
    """``fit`` printed "+12% against paper's" for a ROM 12% smaller."""
    from tangent_unit.commands.fit import _against, _psnr
    assert _against(saving) == words
    # ... and "(paper None dB, 0)" for a picture identical to the classic one.
    assert _psnr(None) == "identical" and _psnr(48.123) == "PSNR 48.12 dB"


def test_huge_inputs_leak_no_numpy_warning(tmp_path, capsys):
    """``model`` on inputs of 1e300 printed NumPy's RuntimeWarning (overflow in the normals'
    length) on stderr beside its own warning."""
    import numpy as np
    np.save(tmp_path / "huge.npy", np.full((4, 6), 1e300))
    assert main(["model", str(tmp_path / "huge.npy"), str(tmp_path / "out.npz")]) == 0
    err = capsys.readouterr().err
    assert "RuntimeWarning" not in err and err.startswith(
        "tangent-unit model: warning: 4 of 4 normals are not unit vectors")




def test_model_bench_times_every_configuration_warm(tmp_path, monkeypatch, capsys):
    """``model-bench --configs paper,paper`` took its ratios against a cold first row (the
    graph compiled inside the first timing); each configuration is now compiled before any
    of its timings."""
    import tangent_unit.commands.model_bench as command
    import tangent_unit.models.evaluate as evaluate
    events = []
    real_best, real_program = command._best, evaluate.Program
    monkeypatch.setattr(command, "_best", lambda *a: events.append("time") or real_best(*a))
    monkeypatch.setattr(evaluate, "Program",
                        lambda graph: events.append("compile") or real_program(graph))
    path = _paper(tmp_path, name="never-compiled", out_rounding="nearest")
    assert main(["model-bench", "--vectors", "20000", "--repeat", "1", "--configs", path,
                 "--json"]) == 0
    assert events[0] == "compile" and events.count("compile") == 1


def test_an_rsqrt_table_finer_than_its_inputs_is_one_line():
    """An rsqrt configuration whose table's cells are finer than h's bits failed with NumPy's
    "negative shift count"."""
    from tangent_unit.models.config import preset
    with pytest.raises(ValueError, match=r"^`rom_entries` must be at most 2\*\*13 for an rsqrt "
                                         r"table on s1.6 inputs with `rom_format` u-1.17 \(a "
                                         r"cell must leave m a bit to interpolate on\), not "
                                         r"65536$"):
        preset("floor").replace(rom_entries=65536, in_format="s1.6")
    # The largest it allows builds.
    assert preset("floor").replace(rom_entries=8192, in_format="s1.6").rom_entries == 8192
