import json

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.models.fixed_model import transform_floats
from tangent_unit.cli import main
from tests.tangent_unit._cli import usage_error


def test_model_round_trip(tmp_path, capsys):
    rng = np.random.default_rng(3)
    vectors = rng.normal(size=(500, 6)) * 0.5
    np.save(tmp_path / "in.npy", vectors)
    assert main(["model", "--config", "accurate", str(tmp_path / "in.npy"),
                 str(tmp_path / "out.npz")]) == 0
    data = np.load(tmp_path / "out.npz")
    out, result = transform_floats(vectors, preset("accurate"))
    np.testing.assert_array_equal(data["out"], out)
    np.testing.assert_array_equal(data["codes"], result.codes)
    np.testing.assert_array_equal(data["flags"], result.flags)
    assert data["codes"].dtype == np.int64 and data["out"].dtype == np.float64
    assert "500 vectors through accurate" in capsys.readouterr().out
    assert [p.name for p in tmp_path.iterdir()] != [] and \
        not any(p.name.startswith(".tmp-") for p in tmp_path.iterdir())


def test_model_config_file(tmp_path):
    path = tmp_path / "mine.json"
    path.write_text(preset("paper").replace(name="mine", out_rounding="nearest").to_json())
    np.save(tmp_path / "in.npy", np.zeros((3, 6)))
    assert main(["model", "--config", str(path), str(tmp_path / "in.npy"),
                 str(tmp_path / "o.npz")]) == 0


@pytest.mark.parametrize("argv, message", [
    (["model", "--config", "nope", "IN", "OUT.npz"],
     "tangent-unit model: error: unknown configuration 'nope'; expected one of paper, "
     "paper-ii2, paper-pipelined, accurate, nxz, cheap, wide, floor, paper-asset, floor-asset, "
     "each also as NAME-closed (its timing-closed form)"),
    (["model", "IN", "OUT.np"], "tangent-unit model: error: OUT must end in .npz, not 'OUT.np'"),
])
def test_usage_errors_exit_2(argv, message, capsys):
    assert usage_error(argv, capsys) == message


def test_bad_values_fail_in_one_line(tmp_path, capsys):
    np.save(tmp_path / "nan.npy", np.array([[0.0, np.inf, 0, 0, 1, 0]]))
    assert main(["model", str(tmp_path / "nan.npy"), str(tmp_path / "o.npz")]) == 1
    assert capsys.readouterr().err == ("tangent-unit model: error: input values must be finite, "
                                       "not inf (at index (0, 1))\n")
    np.save(tmp_path / "shape.npy", np.zeros((4, 5)))
    assert main(["model", str(tmp_path / "shape.npy"), str(tmp_path / "o.npz")]) == 1
    assert "must have shape (n, 6)" in capsys.readouterr().err
    assert not (tmp_path / "o.npz").exists()


def test_config_prints_json(capsys):
    assert main(["config", "--config", "accurate"]) == 0
    assert json.loads(capsys.readouterr().out)["rom_index"] == "segmented"


def test_model_bench_json(tmp_path, capsys):
    path = tmp_path / "mine.json"
    path.write_text(preset("paper").replace(name="mine", out_rounding="nearest").to_json())
    assert main(["model-bench", "--vectors", "20000", "--repeat", "1", "--configs",
                 f"paper,{path}", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    threads = list(dict.fromkeys((1, data["cores"])))
    loops = [f"compiled loop, {k} core{'s' * (k > 1)}" for k in threads]
    assert [(r["config"], r["variant"]) for r in data["rows"]] == [
        *((name, v) for name in ("paper", "mine") for v in (*loops, "NumPy evaluator")),
        ("float32", "float32 NumPy, formula (9)"),
        *(("bound 6xint16", f"memory bound, 19 B a vector, {k} core{'s' * (k > 1)}")
          for k in threads)]
    assert all(r["vectors_per_s"] > 0 for r in data["rows"]) and data["rows"][0]["ratio"] == 1
    # One entry a configuration: every rate and the ratios.
    assert [e["config"] for e in data["configs"]] == ["paper", "mine"]
    paper = data["configs"][0]
    assert paper["engine"] == "compiled" and paper["compiled_1"] > paper["numpy"] > 0
    assert paper["compiled_1_over_bound"] == paper["compiled_1"] / paper["bound_1"]
    assert {"float32", "float32_over_numpy", f"bound_{threads[-1]}"} <= set(paper)
    assert main(["model-bench", "--vectors", "20000", "--repeat", "1", "--configs",
                 "paper"]) == 0
    out = capsys.readouterr().out
    assert "Mvec/s" in out and out.splitlines()[2].startswith("paper ")


def test_model_bench_usage_errors(capsys):
    assert "unknown configuration 'nope'" in usage_error(["model-bench", "--configs",
                                                          "paper,nope"], capsys)


def _unit_rows(count, seed=5):
    rng = np.random.default_rng(seed)
    rows = rng.normal(size=(count, 6))
    rows[:, :3] /= np.linalg.norm(rows[:, :3], axis=1, keepdims=True)
    rows[:, 3:] /= np.linalg.norm(rows[:, 3:], axis=1, keepdims=True)
    return rows


def test_non_unit_normals_are_counted_on_stderr(tmp_path, capsys):
    vectors = _unit_rows(1000)
    vectors[10, 3:] = (0, 0, 0)
    vectors[20, 3:] = (0, 0.5, 0)
    vectors[30, 3:] *= 1.02
    vectors[40, 3:] *= 1.005          # within the tolerance
    vectors[50, :3] *= 0.5            # A is not checked: its length only scales the output
    np.save(tmp_path / "in.npy", vectors)
    assert main(["model", str(tmp_path / "in.npy"), str(tmp_path / "out.npz")]) == 0
    captured = capsys.readouterr()
    assert captured.err == ("tangent-unit model: warning: 3 of 1000 normals are not unit "
                            "vectors (| |N| - 1 | > 0.01): the transform is not a rotation; "
                            "normalize N first\n")
    assert captured.out.startswith("1000 vectors through paper")
    assert len(np.load(tmp_path / "out.npz")["out"]) == 1000


def test_unit_normals_give_no_warning(tmp_path, capsys):
    np.save(tmp_path / "in.npy", _unit_rows(100))
    assert main(["model", str(tmp_path / "in.npy"), str(tmp_path / "out.npz")]) == 0
    assert capsys.readouterr().err == ""


def test_a_unit_in_the_assets_frame_takes_its_frame_columns(tmp_path, capsys):
    from tangent_unit.models.config import preset
    from tangent_unit.models.fixed_model import encode_frame, transform_floats
    from tangent_unit.models.reference import random_unit_pairs
    a, n = random_unit_pairs(50, seed=3)
    theta = np.linspace(-3, 3, 50)
    frame = np.stack([np.cos(theta), np.sin(theta), np.where(theta < 0, -1.0, 1.0)], axis=1)
    np.save(tmp_path / "in.npy", np.concatenate([a, n, frame], axis=1))
    assert main(["model", "--config", "paper-asset", str(tmp_path / "in.npy"),
                 str(tmp_path / "out.npz")]) == 0
    got = np.load(tmp_path / "out.npz")["codes"]
    want = transform_floats(np.concatenate([a, n], axis=1), preset("paper-asset"),
                            frame=frame)[1].codes
    assert np.array_equal(got, want)
    assert encode_frame(frame, preset("paper-asset"))[:, 2].tolist() == (theta < 0).tolist()
    # Without the frame columns: the identity rotation, paper's outputs.
    np.save(tmp_path / "plain.npy", np.concatenate([a, n], axis=1))
    assert main(["model", "--config", "paper-asset", str(tmp_path / "plain.npy"),
                 str(tmp_path / "p.npz")]) == 0
    assert main(["model", "--config", "paper", str(tmp_path / "plain.npy"),
                 str(tmp_path / "q.npz")]) == 0
    assert np.array_equal(np.load(tmp_path / "p.npz")["codes"],
                          np.load(tmp_path / "q.npz")["codes"])
    # A NaN in the frame columns is one line.
    frame[7, 1] = np.nan
    np.save(tmp_path / "bad.npy", np.concatenate([a, n, frame], axis=1))
    capsys.readouterr()
    assert main(["model", "--config", "paper-asset", str(tmp_path / "bad.npy"),
                 str(tmp_path / "b.npz")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("tangent-unit model: error: `frame` must hold finite numbers, not ")
    assert err.rstrip().endswith("(row 7)") and not (tmp_path / "b.npz").exists()
