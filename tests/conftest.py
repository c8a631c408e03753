"""Shared fixtures: the real place-and-route runs of ``paper`` on every target and the
iCEBreaker build, done once a session (once for all of pytest-xdist's workers) into a scratch
cache, which the flow, command-line and docs tests all read."""

import fcntl
import json

import pytest

from tests.fpga.runs import TOOLS_INSTALLED, counting_tools


def _session_root(tmp_path_factory, worker_id):
    """The folder every worker of this run shares (the workers' own base folders' parent),
    or this process's own where pytest runs without workers."""
    base = tmp_path_factory.getbasetemp()
    return base if worker_id == "master" else base.parent


def _once(tmp_path_factory, worker_id, name, make):
    """``make()`` (JSON data) made by the first worker that asks and read by the others: a
    real place and route made once a run, not once a worker."""
    path = _session_root(tmp_path_factory, worker_id) / f"{name}.json"
    with open(f"{path}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if path.is_file():
            return json.loads(path.read_text(encoding="utf-8"))
        data = json.loads(json.dumps(make()))       # as the other workers will read it
        path.write_text(json.dumps(data), encoding="utf-8")
        return data


@pytest.fixture(scope="session")
def synth_cache(tmp_path_factory, worker_id):
    """A scratch cache directory for the run's synthesis results, shared by its workers."""
    folder = _session_root(tmp_path_factory, worker_id) / "synth-cache"
    folder.mkdir(exist_ok=True)
    return folder


@pytest.fixture(scope="session")
def paper_runs(synth_cache, tmp_path_factory, worker_id):
    """``{target: [result, tool runs]}`` of ``paper`` at seed 1, placed and routed for real
    (once a run)."""
    if not TOOLS_INSTALLED:
        pytest.skip("the YoWASP tools are not installed")

    def make():
        from tangent_unit.fpga import synthesize
        from tangent_unit.models.config import preset
        runs = {}
        for name in ("ecp5-25k", "ice40-up5k", "gowin-gw1nr9"):
            with counting_tools() as calls:
                result = synthesize(preset("paper"), name, seed=1, cache_dir=synth_cache,
                                    shipped=False)
            runs[name] = (result, list(calls))
        return runs
    return _once(tmp_path_factory, worker_id, "paper-runs", make)


@pytest.fixture(scope="session", autouse=True)
def map_cache(tmp_path_factory, worker_id):
    """Converted normal maps go to a scratch folder for the run (shared by its workers: the
    cache writes atomically), not ~/.cache."""
    from tangent_unit.scenes.mapcache import MAP_CACHE_ENV
    folder = _session_root(tmp_path_factory, worker_id) / "map-cache"
    folder.mkdir(exist_ok=True)
    patch = pytest.MonkeyPatch()
    patch.setenv(MAP_CACHE_ENV, str(folder))
    yield folder
    patch.undo()


@pytest.fixture(autouse=True)
def fresh_exports():
    """Each test elaborates its own designs: the exports a test before it kept
    (``rtl.export.export_files``'s memo) are forgotten, so that a test that patches a
    generator sees the design it made."""
    from tangent_unit.rtl.export import clear_export_memo
    clear_export_memo()
    yield
    clear_export_memo()


@pytest.fixture(scope="session", autouse=True)
def verilator_cache(tmp_path_factory, worker_id):
    """Verilator builds go to a scratch folder for the run (shared by its tests and its
    workers, so a Verilog built once is not built again; a build is renamed into place
    whole), not ~/.cache."""
    from tangent_unit.sim.verilator import CACHE_ENV
    folder = _session_root(tmp_path_factory, worker_id) / "verilator-cache"
    folder.mkdir(exist_ok=True)
    patch = pytest.MonkeyPatch()
    patch.setenv(CACHE_ENV, str(folder))
    yield folder
    patch.undo()


@pytest.fixture(scope="session")
def board_run(synth_cache, tmp_path_factory, worker_id):
    """``[result, script runs]`` of ``paper``'s timing-closed self-test built for real for the
    iCEBreaker (the cheapest board build), into the run's scratch cache (once a run)."""
    if not TOOLS_INSTALLED:
        pytest.skip("the YoWASP tools are not installed")

    def make():
        from tangent_unit.fpga import board_config, build_board
        from tangent_unit.models.config import preset
        from tests.fpga.runs import counting_board_builds
        out = tmp_path_factory.mktemp("board-out")
        with counting_board_builds() as calls:
            result = build_board(board_config(preset("paper")), "icebreaker",
                                 out_dir=str(out), cache_dir=synth_cache)
        return result, list(calls)
    return _once(tmp_path_factory, worker_id, "board-run", make)
