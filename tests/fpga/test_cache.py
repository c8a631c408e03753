import os

from fpga import CACHE_ENV, default_cache_dir
from fpga.cache import cache_file, load_result, store_result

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
