import json

import pytest

from tangent_unit.scenes.scene import KHRONOS
from tangent_unit.scenes.recommend import RECOMMENDED
from tangent_unit.scenes.report import FILES
from tangent_unit.cli import main
from tests.tolerances import SCENE_WORST_LEVELS
from tangent_unit.sim import verilator
from tests.tangent_unit._cli import usage_error

pytestmark = pytest.mark.sim        # a tile through the RTL


def test_scene_writes_pictures_and_json(tmp_path, capsys):
    out = tmp_path / "sphere"
    assert main(["scene", "--scene", "sphere", "--config", "accurate", "-o", str(out),
                 "--size", "64", "--rtl-tile", "4", "--rtl-sim", "amaranth"]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(FILES)
    data = json.loads((out / "scene.json").read_text())
    assert data["scene"] == "sphere" and data["config"] == "accurate" and data["size"] == 64
    assert data["worst_levels"] >= 0
    assert data["psnr_db"] is None or data["psnr_db"] > 30
    assert data["rtl"]["bit_exact"] is True and data["rtl"]["vectors"] == 3 * 16
    line = capsys.readouterr().out.splitlines()
    assert line[0].startswith("sphere through accurate: ")
    assert data["rtl"]["simulator"].startswith("Amaranth ")
    assert line[1] == (f"RTL tile 4x4 ({data['rtl']['simulator']}): 48 vectors, "
                       f"{data['rtl']['cycles']} cycles, 0 mismatches against the model "
                       f"({data['seconds']['rtl']:.2f} s)")
    # accurate's schedule (ii2) gains nothing from run-time skip: said, not measured.
    skip = data["skip"]
    assert skip["available"] is False and skip["image_unchanged"] is True
    assert line[2] == (f"run-time skip: {skip['frame_fraction']:.1%} of the frame's vectors "
                       f"could take the short path, the picture unchanged; {skip['why']}")


def test_scene_measures_run_time_skip(tmp_path, capsys):
    out = tmp_path / "sphere"
    assert main(["scene", "--scene", "sphere", "--config", "paper", "-o", str(out), "--size",
                 "64", "--rtl-tile", "0", "--skip-pixels", "200", "--rtl-sim", "amaranth"]) == 0
    skip = json.loads((out / "scene.json").read_text())["skip"]
    assert skip["config"] == "paper-skip" and skip["available"] and skip["bit_exact"]
    assert skip["pixels"] == 200 and skip["vectors"] == 600
    assert skip["image_unchanged"] and skip["worst_levels_vs_without"] == 0
    assert skip["cycles_per_vector_without_skip"] == 4.0
    assert 0 < skip["fraction"] < 0.5 and skip["cycles_per_vector"] < 4.0
    assert capsys.readouterr().out.splitlines()[1] == (
        f"run-time skip (paper-skip): {skip['fraction']:.1%} of 600 vectors took the short "
        f"path, {skip['cycles_per_vector']:.3f} cycles a vector against 4.000 without "
        f"({skip['speedup']:.3f}x), the picture unchanged")


def test_scene_runs_the_whole_frame_through_verilator_by_default(tmp_path, capsys):
    out = tmp_path / "sphere"
    assert main(["scene", "--scene", "sphere", "--config", "paper", "-o", str(out),
                 "--size", "32"]) == 0
    data = json.loads((out / "scene.json").read_text())
    rtl, skip = data["rtl"], data["skip"]
    assert rtl["whole_frame"] and rtl["tile"] == {"column": 0, "row": 0, "size": 32}
    assert rtl["pixels"] == data["pixels"] and rtl["vectors"] == 3 * data["pixels"]
    assert rtl["bit_exact"] and rtl["worst_levels_vs_model"] == 0
    # Every covered pixel's vectors in the skip figures too, under the same simulator.
    assert skip["simulator"] == "verilator" and skip["pixels"] == data["pixels"]
    assert skip["bit_exact"]
    # The whole frame's RTL picture is the model's, pixel for pixel.
    assert (out / "rtl-tile.png").read_bytes() == (out / "model.png").read_bytes()
    assert capsys.readouterr().out.splitlines()[1].startswith(
        f"RTL, whole frame ({rtl['simulator']}): {rtl['vectors']} vectors, ")


def test_scene_under_amaranth_runs_a_tile_and_a_sample(tmp_path):
    out = tmp_path / "sphere"
    assert main(["scene", "--scene", "sphere", "--config", "paper", "-o", str(out),
                 "--size", "80", "--rtl-sim", "amaranth", "--skip-pixels", "20", "-q"]) == 0
    data = json.loads((out / "scene.json").read_text())
    assert data["rtl"]["simulator"].startswith("Amaranth ") and not data["rtl"]["whole_frame"]
    assert data["rtl"]["tile"]["size"] == 64 and data["rtl"]["bit_exact"]
    assert data["skip"]["simulator"] == "amaranth" and data["skip"]["pixels"] == 20


def test_without_verilator_the_scene_says_so_and_runs_amaranth(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(verilator, "available", lambda: None)
    out = tmp_path / "sphere"
    assert main(["scene", "--scene", "sphere", "--config", "paper", "-o", str(out),
                 "--size", "16", "--skip-pixels", "0"]) == 0
    assert capsys.readouterr().err == (
        "tangent-unit scene: note: Verilator is not installed; the RTL runs under Amaranth's "
        "simulator, a tile and a sample of the frame, not the whole frame\n")
    assert json.loads((out / "scene.json").read_text())["rtl"]["simulator"].startswith(
        "Amaranth ")
    assert main(["scene", "--scene", "sphere", "-o", str(tmp_path / "o"), "--size", "16",
                 "--rtl-sim", "verilator"]) == 1
    assert capsys.readouterr().err == (
        "tangent-unit scene: error: --rtl-sim verilator: no `verilator` program on the PATH; "
        "install it, or take --rtl-sim amaranth\n")
    assert not (tmp_path / "o").exists()


def test_scene_without_a_tile(tmp_path):
    out = tmp_path / "floor"
    assert main(["scene", "--scene", "floor", "-o", str(out), "--size", "32",
                 "--rtl-tile", "0", "--rtl-sim", "amaranth", "-q"]) == 0
    assert "rtl-tile.png" not in {p.name for p in out.iterdir()}
    assert "rtl" not in json.loads((out / "scene.json").read_text())


def test_unknown_scene_is_a_usage_error_and_no_folder(tmp_path, capsys):
    out = tmp_path / "x"
    with pytest.raises(SystemExit) as done:
        main(["scene", "--scene", "bareel", "-o", str(out)])
    assert done.value.code == 2
    assert capsys.readouterr().err.splitlines()[-1] == (
        "tangent-unit scene: error: unknown scene 'bareel'; expected one of barrel, sphere, "
        "floor, torus or a glTF file (.glb or .gltf); did you mean 'barrel'?")
    assert not out.exists()


def test_invalid_glb_is_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.glb"
    bad.write_bytes(b"glTF\x02\x00\x00\x00\x10\x00\x00\x00junk")
    assert main(["scene", "--scene", str(bad), "-o", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"tangent-unit scene: error: {bad}: not a valid glTF 2.0 binary file")
    assert err.count("\n") == 1


def test_missing_tangents_warn_on_stderr(tmp_path, capsys, barrel_without_tangents):
    assert main(["scene", "--scene", barrel_without_tangents, "-o", str(tmp_path / "o"),
                 "--size", "32", "--rtl-tile", "0", "--skip-pixels", "0"]) == 0
    assert capsys.readouterr().err == (
        f"tangent-unit scene: warning: {barrel_without_tangents}: mesh 'Cylinder.015' "
        f"primitive 0 has no TANGENT attribute; using MikkTSpace tangents\n")


@pytest.fixture
def barrel_without_tangents(tmp_path):
    import pygltflib
    from tangent_unit.scenes.scene import BARREL
    gltf = pygltflib.GLTF2().load_binary(str(BARREL))
    gltf.meshes[0].primitives[0].attributes.TANGENT = None
    path = tmp_path / "plain.glb"
    gltf.save_binary(str(path))
    return str(path)


@pytest.mark.parametrize("argv, message", [
    (["--size", "8"], "--size must be between 16 and 2048, not 8"),
    (["--size", "32", "--rtl-tile", "33"], "--rtl-tile must be between 0 and --size (32), not 33"),
    (["--size", "16", "--rtl-tile", "0", "--skip-pixels", "257"],
     "--skip-pixels must be between 0 and the picture's 256 pixels, not 257"),
])
def test_bad_sizes_are_usage_errors(argv, message, capsys, tmp_path):
    assert usage_error(["scene", "--scene", "sphere", "-o", str(tmp_path), *argv], capsys) == \
        f"tangent-unit scene: error: {message}"


def test_scene_without_config_renders_the_recommended_one(tmp_path, capsys):
    out = tmp_path / "mirror"
    assert main(["scene", "--scene", str(KHRONOS["NormalTangentMirrorTest"]), "-o", str(out),
                 "--size", "128", "--rtl-tile", "16", "--skip-pixels", "0", "--rtl-sim",
                 "amaranth"]) == 0
    summary = json.loads((out / "scene.json").read_text())
    assert summary["config"] == RECOMMENDED == "paper-asset"
    assert summary["configuration"]["frame"] == "asset"
    assert summary["axis"] == "per triangle" and summary["rtl"]["bit_exact"]
    assert summary["worst_levels"] <= SCENE_WORST_LEVELS
    assert summary["p99_9_levels"] <= summary["worst_levels"]


def test_scene_through_floor_runs_and_says_skip_is_not_available(tmp_path, capsys):
    # floor's datapath has no short path: the skip figures say so instead of failing.
    out = tmp_path / "floor"
    assert main(["scene", "--scene", "floor", "--config", "floor", "-o", str(out), "--size",
                 "32", "--rtl-tile", "0", "--rtl-sim", "amaranth"]) == 0
    skip = json.loads((out / "scene.json").read_text())["skip"]
    assert skip["config"] is None and not skip["available"]
    assert skip["why"] == ("`skip` must be 'none' when `r_from` is 'rsqrt' (its datapath has "
                           "no short path: A . N is known only after its last products), not "
                           "'facing'")
    assert capsys.readouterr().out.splitlines()[-1] == f"run-time skip: not available: " \
        f"{skip['why']}"


def test_a_clamped_pole_on_the_picture_is_warned_of(tmp_path, capsys):
    # The floor's every normal is on the paper's pole: paper's clamp lights it by N.L alone.
    assert main(["scene", "--scene", "floor", "--config", "paper", "-o", str(tmp_path / "a"),
                 "--size", "32", "--rtl-tile", "0", "--skip-pixels", "0", "-q"]) == 0
    summary = json.loads((tmp_path / "a" / "scene.json").read_text())
    assert summary["pole_pixels"] == 1.0
    assert capsys.readouterr().err == (
        "tangent-unit scene: warning: 100.0% of the pixels have N on the pole of the reference "
        "axis of paper, where its `clamp` pole policy outputs x = y = 0 (lit by N.L alone); "
        "the `axis` pole policy or the asset's frame (`paper-asset`) lights them\n")
    # In the asset's frame each triangle is sent about an axis whose pole is off it.
    assert main(["scene", "--scene", "floor", "-o", str(tmp_path / "b"), "--size", "32",
                 "--rtl-tile", "0", "--skip-pixels", "0", "-q"]) == 0
    summary = json.loads((tmp_path / "b" / "scene.json").read_text())
    assert summary["pole_pixels"] == 0.0 and summary["warnings"] == []
    assert capsys.readouterr().err == ""


def test_a_run_into_an_earlier_runs_folder_leaves_no_stale_picture(tmp_path):
    """A run with --rtl-tile 0 into the folder of a run with a tile left the old
    rtl-tile.png beside the new pictures, as if it were theirs; a file of the user's stays."""
    out = tmp_path / "s"
    assert main(["scene", "--scene", "sphere", "--size", "32", "--rtl-tile", "8",
                 "--skip-pixels", "0", "--rtl-sim", "amaranth", "-o", str(out), "-q"]) == 0
    assert (out / "rtl-tile.png").exists()
    (out / "notes.txt").write_text("mine")
    assert main(["scene", "--scene", "sphere", "--size", "32", "--rtl-tile", "0",
                 "--skip-pixels", "0", "-o", str(out), "-q"]) == 0
    assert not (out / "rtl-tile.png").exists() and (out / "notes.txt").read_text() == "mine"
