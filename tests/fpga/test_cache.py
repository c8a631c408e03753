import os

from tangent_unit.fpga import CACHE_ENV, default_cache_dir
from tangent_unit.fpga.cache import cache_file, load_result, store_result

KEY = {"config": {"name": "paper"}, "target": "ecp5-25k", "seed": 1, "tools": {"x": "1"}}


def test_store_then_load(tmp_path):
    store_result(tmp_path / "c", KEY, {"fmax_mhz": 60.0})
    assert load_result(tmp_path / "c", KEY) == {"fmax_mhz": 60.0}
    assert [p.name for p in (tmp_path / "c").iterdir()] == [os.path.basename(
        cache_file(tmp_path / "c", KEY))]                   # no temporary file left


def test_other_key_or_bad_file_is_a_miss(tmp_path):
    store_result(tmp_path, KEY, {"fmax_mhz": 60.0})
    assert load_result(tmp_path, {**KEY, "seed": 2}) is None
    assert load_result(tmp_path, {**KEY, "tools": {"x": "2"}}) is None
    with open(cache_file(tmp_path, KEY), "w", encoding="utf-8") as file:
        file.write('{"key": ')                             # an interrupted writer's leftovers
    assert load_result(tmp_path, KEY) is None
    assert load_result(tmp_path / "missing", KEY) is None


def test_cache_directory(monkeypatch, tmp_path):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    assert default_cache_dir() == str(tmp_path)
    monkeypatch.delenv(CACHE_ENV)
    monkeypatch.setenv("HOME", str(tmp_path))
    assert default_cache_dir() == os.path.join(str(tmp_path), ".cache", "tangent-unit",
                                               "synth")


def test_shipped_results_hit_only_their_own_key(tmp_path):
    from tangent_unit.fpga.cache import load_shipped, shipped_text
    path = tmp_path / "results.json"
    path.write_text(shipped_text([(KEY, {"fmax_mhz": 60.0}),
                                  ({**KEY, "seed": 3}, {"fmax_mhz": 61.0})]))
    assert load_shipped(KEY, str(path)) == {"fmax_mhz": 60.0}
    assert load_shipped({**KEY, "seed": 3}, str(path)) == {"fmax_mhz": 61.0}
    assert load_shipped({**KEY, "seed": 2}, str(path)) is None
    assert load_shipped({**KEY, "tools": {"x": "2"}}, str(path)) is None
    assert load_shipped(KEY, str(tmp_path / "missing.json")) is None
    # Stable text: the same entries in another order give the same file.
    assert shipped_text([({**KEY, "seed": 3}, {"fmax_mhz": 61.0}), (KEY, {"fmax_mhz": 60.0})]) \
        == path.read_text()


def test_synthesize_takes_a_shipped_result_without_tools(tmp_path, monkeypatch):
    """A fresh cache and no tools: a result shipped under this run's exact key comes back;
    ``shipped=False`` goes to the tools."""
    import pytest

    import tangent_unit.fpga.cache

    from tangent_unit import fpga
    import tangent_unit.fpga.flow
    from tangent_unit import fpga
    from tangent_unit.fpga import synthesize
    from tangent_unit.fpga.cache import shipped_text
    from tangent_unit.fpga.flow import result_key
    from tangent_unit.models.config import preset

    config = preset("paper")
    key = result_key(config, "ecp5-25k", 1)
    path = tmp_path / "results.json"
    path.write_text(shipped_text([(key, {"fmax_mhz": 1.5})]))
    monkeypatch.setattr(fpga.cache, "SHIPPED_FILE", str(path))
    monkeypatch.setattr(fpga.flow, "load_shipped",
                        lambda k: fpga.cache.load_shipped(k, str(path)))

    def refuse(*args, **kwargs):
        raise RuntimeError("a tool ran")
    monkeypatch.setattr(fpga.flow, "run_tool", refuse)
    hit = synthesize(config, "ecp5-25k", cache_dir=tmp_path / "c")
    assert hit == {"fmax_mhz": 1.5, "config": "paper", "config_json": config.to_dict()}
    # The key is the hardware: the same design under another name is the same result, told
    # under the name asked for.
    renamed = config.replace(name="mine")
    assert result_key(renamed, "ecp5-25k", 1) == key
    assert synthesize(renamed, "ecp5-25k", cache_dir=tmp_path / "c")["config"] == "mine"
    with pytest.raises(RuntimeError, match="a tool ran"):
        synthesize(config, "ecp5-25k", cache_dir=tmp_path / "c", shipped=False)
    with pytest.raises(RuntimeError, match="a tool ran"):
        synthesize(config, "ecp5-25k", seed=2, cache_dir=tmp_path / "c")
