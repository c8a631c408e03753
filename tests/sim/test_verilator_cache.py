"""Verilator's build cache: one build per Verilog (by digest), whole or built again, safe
for two builders at once, and a cache that cannot be written only not used."""

import json
import os
import shutil
import threading

import numpy as np
import pytest

from tangent_unit.models.config import preset
from tangent_unit.rtl.export import VERILOG_FILE, write_export
from tangent_unit.sim import random_vectors, verilator
from tangent_unit.sim.external import run_external, write_stream
from ._tools import require

pytestmark = pytest.mark.sim

PAPER = preset("paper")


@pytest.fixture(scope="module")
def vectors():
    return random_vectors(300, PAPER, seed=5)[:2]


def _run(tmp_path, vectors, cache, name, **kwargs):
    require(verilator.available(), "verilator")
    return run_external(verilator, *vectors, PAPER, str(tmp_path / name), cache_dir=str(cache),
                        p_in=0.1, p_out=0.1, **kwargs)


@pytest.fixture(scope="module")
def built(tmp_path_factory, vectors):
    """A cache holding paper's build, made once for the module (the first run: a miss);
    each test takes a copy of it."""
    folder = tmp_path_factory.mktemp("verilator-built")
    first = _run(folder, vectors, folder / "cache", "one")
    return folder / "cache", first


@pytest.fixture
def cache(built, tmp_path):
    copy = tmp_path / "cache"
    shutil.copytree(built[0], copy, symlinks=True)
    return copy


def test_a_second_run_of_the_same_verilog_takes_the_cached_build(tmp_path, vectors, built,
                                                                  cache):
    first = built[1]
    again = _run(tmp_path, vectors, cache, "two")
    assert not first.build_cached and again.build_cached
    assert first.result.ok and again.result.ok
    assert np.array_equal(first.result.codes, again.result.codes)
    assert again.warnings == first.warnings
    assert len(os.listdir(cache)) == 1
    # The stream's length is read at run time: a longer stream, the same build.
    longer = random_vectors(700, PAPER, seed=6)[:2]
    third = _run(tmp_path, longer, cache, "three")
    assert third.build_cached and third.result.ok and len(third.result.codes) == 700


def test_other_verilog_is_another_build(tmp_path, vectors, cache):
    other = run_external(verilator, *vectors, preset("paper-ii2"), str(tmp_path / "two"),
                         cache_dir=str(cache))
    assert not other.build_cached and other.result.ok
    assert len(os.listdir(cache)) == 2


def test_a_damaged_build_is_built_again(tmp_path, vectors, cache):
    """Seen to fail: without the binary's digest check, the truncated binary runs (and
    fails)."""
    (entry,) = os.listdir(cache)
    binary = cache / entry / "obj" / "Vbench"
    binary.write_bytes(binary.read_bytes()[:1000])
    again = _run(tmp_path, vectors, cache, "two")
    assert not again.build_cached and again.result.ok
    assert _run(tmp_path, vectors, cache, "three").build_cached


def test_a_record_of_another_key_is_a_miss(cache):
    """A build whose record names another key, or that is not JSON, is not taken (the
    damaged build's test shows a miss is built again)."""
    (entry,) = os.listdir(cache)
    meta = cache / entry / "build.json"
    key = json.loads(meta.read_text())["key"]
    assert verilator._cached(str(cache / entry), key) == {}
    meta.write_text(meta.read_text().replace('"key": "', '"key": "0'))
    assert verilator._cached(str(cache / entry), key) is None
    meta.write_text("{not json")
    assert verilator._cached(str(cache / entry), key) is None


def test_two_builders_of_the_same_verilog_at_once(tmp_path, vectors):
    require(verilator.available(), "verilator")
    cache = tmp_path / "cache"
    benches = []
    for name in ("one", "two"):
        directory = tmp_path / name
        directory.mkdir()
        write_export(PAPER, str(directory))
        benches.append((str(directory), write_stream(str(directory), *vectors, PAPER, p_in=0,
                                                      p_out=0, mean_stall=None, seed=0)))
    built, errors = [], []

    def build(directory, bench):
        try:
            built.append(verilator.build(directory, bench, cache_dir=str(cache)))
        except Exception as error:      # noqa: BLE001 (told by the assertion below)
            errors.append(error)
    threads = [threading.Thread(target=build, args=b) for b in benches]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors and len(built) == 2
    with open(os.path.join(benches[0][0], VERILOG_FILE)) as file:
        key = verilator.build_key(file.read(), benches[0][1])
    assert [name for name in os.listdir(cache) if not name.startswith(".")] == [key[:32]]
    assert not [name for name in os.listdir(cache) if name.startswith(".")]   # no leftovers
    for directory, bench in benches:
        assert os.path.exists(os.path.join(directory, "obj", "Vbench"))
        assert "HANG" not in verilator.run(directory, bench)


def test_a_cache_that_cannot_be_written_is_only_not_used(tmp_path, vectors):
    blocker = tmp_path / "file"
    blocker.write_text("")
    run = _run(tmp_path, vectors, blocker / "cache", "one")
    assert run.result.ok and not run.build_cached
