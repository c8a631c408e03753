"""The sweeps on the engine: ``synth --seeds`` gives the serial run's results bit for bit on
local workers and on a real Dask cluster; the synthesis cache is safe for writers at once
and for a damaged file."""

import json
import multiprocessing

import pytest

from tangent_unit.cli import main
from tangent_unit.fpga import cache, synthesize
from tangent_unit.fpga.flow import _key
from tangent_unit.fpga.targets import target as find_target
from tangent_unit.jobs import Job, run_jobs
from tangent_unit.models.config import preset
from tangent_unit.rtl.export import export_files
from tests.fpga.runs import TOOLS_INSTALLED
from tests.tangent_unit._cli import usage_error

SWEEP = ["synth", "--config", "paper", "--target", "ice40-up5k", "--seeds", "1-5", "--json"]


def _sweep(argv, capsys):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=":0",
                                  silence_logs=40) as local:
        yield local


def test_a_seed_sweep_is_the_same_serial_on_workers_and_on_dask(capsys, cluster, tmp_path,
                                                                 monkeypatch):
    """The shipped results of paper's seeds 1-5 (docs/fpga.md's runs): each seed a job."""
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path))
    serial = _sweep([*SWEEP, "--jobs", "1"], capsys)
    assert serial["seeds"] == [1, 2, 3, 4, 5]
    assert [r["seed"] for r in serial["results"]] == [1, 2, 3, 4, 5]
    assert serial["fmax_mhz"]["median"] == sorted(r["fmax_mhz"] for r in serial["results"])[2]
    assert _sweep([*SWEEP, "--jobs", "2"], capsys) == serial
    assert _sweep([*SWEEP, "--scheduler", cluster.scheduler_address], capsys) == serial


@pytest.mark.parametrize("argv, message", [
    (["--seeds", "5-1"], "--seeds 5-1: the range's end is below its start"),
    (["--seeds", "1,x"], "--seeds must be a range A-B or a list A,B,... of seeds, not '1,x'"),
    (["--seeds", "1,1"], "--seeds 1,1: a seed given twice"),
    (["--seeds", "0-3"], "--seeds 0-3: `seed` must be an integer between 1 and 2147483647, "
                         "not 0"),
    (["--seeds", "1-1001"], "--seeds 1-1001: 1001 seeds; at most 1000"),
    (["--seeds", "1-3", "--seed", "2"], "--seed and --seeds: give one"),
    (["--seeds", "1-3", "--jobs", "0"], "--jobs must be at least 1, not 0"),
    (["--seeds", "1-3", "--scheduler", "localhost:8786"],
     "the scheduler address must be tcp://HOST:PORT, not 'localhost:8786'"),
])
def test_a_bad_sweep_is_one_line(argv, message, capsys):
    assert usage_error(["synth", "--config", "paper", "--target", "ice40-up5k", *argv],
                       capsys) == f"tangent-unit synth: error: {message}"


def test_the_largest_sweep_is_taken():
    from tangent_unit.commands.synth import MAX_SEEDS, parse_seeds
    assert parse_seeds(f"1-{MAX_SEEDS}") == list(range(1, MAX_SEEDS + 1))
    assert parse_seeds("7") == [7] and parse_seeds("3,1,2") == [3, 1, 2]


def _writer(directory, key, rounds):
    for k in range(rounds):
        cache.store_result(directory, key, {"fmax_mhz": float(k), "pad": "x" * (k * 37 % 5000)})


def test_writers_at_once_never_leave_a_half_written_result(tmp_path):
    """Two processes store the same key 300 times each while this one reads it: every read
    is a miss or a whole result, never a crash or a torn one."""
    key = {"config": "paper", "seed": 1}
    context = multiprocessing.get_context("forkserver")
    writers = [context.Process(target=_writer, args=(str(tmp_path), key, 300))
               for _ in range(2)]
    for w in writers:
        w.start()
    seen = 0
    while any(w.is_alive() for w in writers):
        hit = cache.load_result(str(tmp_path), key)
        if hit is not None:
            assert set(hit) == {"fmax_mhz", "pad"} and len(hit["pad"]) == \
                int(hit["fmax_mhz"]) * 37 % 5000
            seen += 1
    for w in writers:
        w.join()
        assert w.exitcode == 0
    assert cache.load_result(str(tmp_path), key)["fmax_mhz"] == 299.0
    assert not [p for p in tmp_path.iterdir() if p.suffix != ".json"]   # no temporary left


def test_a_truncated_cache_file_is_a_miss_and_the_result_is_made_again(tmp_path):
    config = preset("paper")
    spec = find_target("ice40-up5k")
    key = _key(config, spec, 1, export_files(config))
    whole = synthesize(config, "ice40-up5k", cache_dir=str(tmp_path))    # the shipped run
    path = cache.cache_file(str(tmp_path), key)
    cache.store_result(str(tmp_path), key, whole)
    with open(path) as file:
        text = file.read()
    with open(path, "w") as file:
        file.write(text[:len(text) // 2])
    assert cache.load_result(str(tmp_path), key) is None
    again = synthesize(config, "ice40-up5k", cache_dir=str(tmp_path))
    assert again == whole


@pytest.mark.slow
@pytest.mark.skipif(not TOOLS_INSTALLED, reason="the YoWASP tools are not installed")
def test_two_synth_runs_of_the_same_configuration_at_once(tmp_path):
    """The tools run twice at once on two workers, both store the same key: both results
    are whole and equal, and the cache holds one whole file."""
    config = preset("paper")
    job = Job("paper ice40-up5k seed 1", synthesize, (config, "ice40-up5k"),
              {"seed": 1, "cache_dir": str(tmp_path), "shipped": False, "cache": False})
    first, second = run_jobs([job, job], workers=2)
    drop = ("seconds", "work_dir")
    assert {k: v for k, v in first.items() if k not in drop} == \
        {k: v for k, v in second.items() if k not in drop}
    assert len(list(tmp_path.glob("*.json"))) == 1
    assert synthesize(config, "ice40-up5k", cache_dir=str(tmp_path), shipped=False)["fmax_mhz"] \
        == first["fmax_mhz"]


def test_a_seed_that_fails_is_named_and_the_others_still_run(monkeypatch, capsys):
    import tangent_unit.commands.synth as command
    ran = []

    def synthesize(config, target, *, seed, **kwargs):
        ran.append(seed)
        if seed == 2:
            raise RuntimeError("nextpnr-ice40 failed (exit 1): see /tmp/x/pnr.log")
        return {"seed": seed}
    monkeypatch.setattr(command, "synthesize", synthesize)
    assert main(["synth", "--config", "paper", "--target", "ice40-up5k", "--seeds", "1-3",
                 "--jobs", "1"]) == 1
    err = capsys.readouterr().err.splitlines()
    assert ran == [1, 2, 3]
    assert err[:2] == [
        "tangent-unit synth: error: 1 of 3 jobs failed (paper ice40-up5k seed 2): "
        "RuntimeError: nextpnr-ice40 failed (exit 1): see /tmp/x/pnr.log",
        "  paper ice40-up5k seed 2: RuntimeError: nextpnr-ice40 failed (exit 1): see "
        "/tmp/x/pnr.log"]
    assert err[2] == "  the first failure's log:"
    assert err[-1] == "    RuntimeError: nextpnr-ice40 failed (exit 1): see /tmp/x/pnr.log"


def test_a_synth_sweep_survives_a_dask_worker_killed_mid_sweep(cluster, tmp_path, monkeypatch):
    """paper's shipped seeds 1-5 on both measured targets (ten jobs, each held a moment)
    on the loopback cluster; one worker killed after the second result: every result comes
    back, bit for bit the serial run's."""
    import os
    import signal
    import distributed
    from . import _work
    monkeypatch.setenv(cache.CACHE_ENV, str(tmp_path))
    config = preset("paper")
    places = [(t, s) for t in ("ice40-up5k", "ecp5-25k") for s in range(1, 6)]
    serial = [synthesize(config, t, seed=s) for t, s in places]
    jobs = [Job(f"paper {t} seed {s}", _work.slow_synth, (config, t, s, 0.5)) for t, s in places]
    with distributed.Client(cluster.scheduler_address) as client:
        victim = sorted(client.run(os.getpid).values())[0]
    killed = []

    def kill(done, total, job, result):
        if done == 2 and not killed:
            os.kill(victim, signal.SIGKILL)
            killed.append(victim)
    assert run_jobs(jobs, scheduler=cluster.scheduler_address, progress=kill) == serial
    assert killed


def test_a_fit_on_the_cluster_chooses_as_one_at_a_time(cluster):
    """``fit``'s candidate ROMs on the loopback cluster (the picture's judge scattered to
    both workers): the same choice and figures as the search in one process."""
    from tangent_unit.scenes.fit import fit_scene
    from tangent_unit.scenes.scene import load_scene

    def chosen(result):
        return result.config, {k: v for k, v in result.summary.items()
                               if k not in ("seconds", "candidates")}
    scene = load_scene("sphere")
    assert chosen(fit_scene(scene, size=64, scheduler=cluster.scheduler_address)) == \
        chosen(fit_scene(scene, size=64))
