"""The sweep engine (tangent_unit/jobs.py): serial, local worker processes and a real Dask
cluster on the loopback address give the same results in the same order; a worker killed
mid-sweep costs a retry; a failed job is reported with its label and the others finish."""

import argparse
import os
import signal
import time

import pytest

from tangent_unit.jobs import (RETRIES, SCHEDULER_ENV, Job, Sweep, SweepError,
                               add_jobs_arguments, executor_of, run_jobs)
from . import _work

JOBS = [Job(f"job {x}", _work.square, (x,)) for x in range(8)]
EXPECTED = [x * x for x in range(8)]


def test_serial_and_processes_give_the_same_results_in_order():
    assert run_jobs(JOBS) == EXPECTED
    told = []
    # The later jobs finish first: the order is the jobs', not the finishing one.
    slow_first = [Job(f"job {x}", _work.square, (x,), {"delay": 0.3 if x < 2 else 0.0})
                  for x in range(8)]
    assert run_jobs(slow_first, workers=2,
                    progress=lambda done, total, job, result: told.append((done, total))) \
        == EXPECTED
    assert told == [(k, 8) for k in range(1, 9)]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_failed_job_is_reported_and_the_others_finish(workers):
    jobs = [Job(f"config-{x}", _work.fails_on, (x, 5)) for x in range(8)]
    with pytest.raises(SweepError) as caught:
        run_jobs(jobs, workers=workers)
    error = caught.value
    assert [f.label for f in error.failures] == ["config-5"]
    assert error.failures[0].error == "ValueError: job 5 is the bad one"
    assert "job 5 is the bad one" in error.failures[0].log
    assert error.results == [x * x if x != 5 else None for x in range(8)]
    assert str(error) == "1 of 8 jobs failed (config-5): ValueError: job 5 is the bad one"


def test_a_worker_that_dies_costs_its_jobs_a_retry(tmp_path):
    marker = str(tmp_path / "died")
    jobs = [Job(f"job {x}", _work.dies_once, (x, marker)) for x in range(8)]
    assert run_jobs(jobs, workers=2) == EXPECTED
    assert os.path.exists(marker)           # it did die once


def test_a_job_that_kills_every_worker_fails_after_its_retries():
    """Which job killed a worker cannot be told; the jobs pending beside it are charged a
    try too, and the one charged its last runs alone, so that only it fails (seen: with
    every pending job failed at the first break, 4 of 8 failed)."""
    jobs = [Job(f"job {x}", _work.always_dies, (x,)) for x in range(8)]
    with pytest.raises(SweepError) as caught:
        run_jobs(jobs, workers=2)
    failures = caught.value.failures
    assert [f.label for f in failures] == ["job 1"]
    assert failures[0].error == f"its worker died {RETRIES + 1} times"
    assert caught.value.results == [0, None, 2, 3, 4, 5, 6, 7]


def test_ctrl_c_cancels_the_sweep_and_stops_its_workers():
    import multiprocessing
    jobs = [Job(f"job {x}", _work.square, (x,), {"delay": 0.2}) for x in range(40)]
    seen = []

    def interrupt(done, total, job, result):
        seen.append(done)
        raise KeyboardInterrupt
    started = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        run_jobs(jobs, workers=2, progress=interrupt)
    assert seen == [1] and time.monotonic() - started < 5     # not the 4 s of all 40
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and [p for p in multiprocessing.active_children()
                                           if "forkserver" not in p.name]:
        time.sleep(0.1)
    assert not [p for p in multiprocessing.active_children() if "forkserver" not in p.name]


def _copies(path):
    return len(path.read_text().splitlines()) if path.exists() else 0


def test_a_sweep_keeps_its_workers_and_sends_the_shared_object_once(tmp_path):
    """Two batches on one sweep: the same workers (their pids), and the shared object copied
    once into each of them, not once a job (seen to fail with it sent in every job's
    arguments: 24 copies)."""
    path = tmp_path / "copies"
    batch = [Job(f"job {x}", _work.scaled_pid, (x,)) for x in range(12)]
    with Sweep(workers=2, shared=_work.Counted(str(path), 3)) as sweep:
        assert sweep.width == 2
        first = sweep.run(batch)
        second = sweep.run(batch)
    assert [r[0] for r in first] == [r[0] for r in second] == [3 * x for x in range(12)]
    pids = {r[1] for r in first + second}
    # A copy for each worker started (one may have started and run nothing).
    assert len(pids) <= 2 and len(pids) <= _copies(path) <= 2
    assert os.getpid() not in pids


def test_a_worker_that_dies_between_batches_costs_nothing(tmp_path):
    """A kept worker killed while it holds no job (out of memory, say): the next batch gets a
    fresh pool and every result. Seen to fail without the check: BrokenProcessPool from the
    next batch's first submit."""
    batch = [Job(f"job {x}", _work.scaled_pid, (x,)) for x in range(6)]
    with Sweep(workers=2, shared=_work.Counted(str(tmp_path / "copies"), 2)) as sweep:
        first = sweep.run(batch)
        for pid in {r[1] for r in first}:
            os.kill(pid, signal.SIGKILL)
        time.sleep(1.0)
        second = sweep.run(batch)
    assert [r[0] for r in first] == [r[0] for r in second] == [2 * x for x in range(6)]
    assert not {r[1] for r in first} & {r[1] for r in second}


def test_a_sweep_on_a_scheduler_runs_only_inside_with():
    with pytest.raises(RuntimeError, match=r"^a Sweep on a Dask scheduler runs its batches "
                                           r"inside `with Sweep\(\.\.\.\) as sweep:`$"):
        Sweep(scheduler="tcp://127.0.0.1:1").run([Job("a", _work.square, (1,))])


def test_a_sweep_of_one_worker_runs_here_on_the_object_itself(tmp_path):
    path = tmp_path / "copies"
    shared = _work.Counted(str(path), 5)
    with Sweep(shared=shared) as sweep:
        assert sweep.width == 1
        assert sweep.run([Job("a", _work.scaled_pid, (2,))]) == [(10, os.getpid())]
    assert _copies(path) == 0


def _args(argv):
    parser = argparse.ArgumentParser()
    add_jobs_arguments(parser)
    return parser.parse_args(argv)


def test_the_executor_arguments(monkeypatch):
    monkeypatch.delenv(SCHEDULER_ENV, raising=False)
    assert executor_of(_args([])) == (os.cpu_count() or 1, None)
    assert executor_of(_args(["--jobs", "1"])) == (1, None)
    assert executor_of(_args(["--scheduler", "tcp://10.0.0.1:8786"]))[1] == "tcp://10.0.0.1:8786"
    monkeypatch.setenv(SCHEDULER_ENV, "tcp://127.0.0.1:9000")
    assert executor_of(_args([]))[1] == "tcp://127.0.0.1:9000"
    with pytest.raises(ValueError, match=r"^--jobs must be at least 1, not 0$"):
        executor_of(_args(["--jobs", "0"]))
    for bad in ("localhost:8786", "tcp://:8786", "tcp://host:port"):
        with pytest.raises(ValueError, match=r"^the scheduler address must be tcp://HOST:PORT, "
                                             rf"not '{bad}'$"):
            executor_of(_args(["--scheduler", bad]))


@pytest.fixture(scope="module")
def cluster():
    """A real Dask scheduler and two worker processes on the loopback address, stopped at
    the end."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=":0",
                                  silence_logs=40) as local:
        yield local


def test_a_dask_cluster_gives_the_serial_results(cluster):
    assert run_jobs(JOBS, scheduler=cluster.scheduler_address) == run_jobs(JOBS)


def test_a_dask_worker_killed_mid_sweep_costs_the_sweep_nothing(cluster):
    distributed = pytest.importorskip("distributed")
    jobs = [Job(f"job {x}", _work.slow_pid, (x, 0.4)) for x in range(12)]
    with distributed.Client(cluster.scheduler_address) as client:
        pids = sorted(client.run(os.getpid).values())
    assert len(pids) == 2
    killed = []

    def kill_one(done, total, job, result):
        if done == 2 and not killed:
            os.kill(pids[0], signal.SIGKILL)
            killed.append(pids[0])
    started = time.monotonic()
    results = run_jobs(jobs, scheduler=cluster.scheduler_address, progress=kill_one)
    assert killed and time.monotonic() - started < 120
    assert [r[0] for r in results] == [x * x for x in range(12)]
    # Some jobs ran on the worker that replaced the killed one, or on the other.
    assert {r[1] for r in results} - {pids[0]}


def test_a_sweep_on_dask_scatters_the_shared_object_to_its_workers(cluster, tmp_path):
    path = tmp_path / "copies"
    batch = [Job(f"job {x}", _work.scaled_pid, (x,)) for x in range(6)]
    with Sweep(scheduler=cluster.scheduler_address,
               shared=_work.Counted(str(path), 7)) as sweep:
        assert sweep.width == 2
        first, second = sweep.run(batch), sweep.run(batch)
    assert [r[0] for r in first] == [r[0] for r in second] == [7 * x for x in range(6)]
    # Scattered: copies on the workers (and one made in passing), not one a job.
    assert _copies(path) <= 4


def test_a_shared_object_the_cluster_cannot_take_is_one_line_and_no_open_client(
        cluster, monkeypatch):
    """Where the cluster takes no copy of the shared object (no worker joined in time: Dask
    raises ``TimeoutError: No valid workers found``), a one-line error naming the scheduler,
    and the client closed. Seen to fail: the TimeoutError itself, the client left open."""
    distributed = pytest.importorskip("distributed")
    closed = []
    real_close = distributed.Client.close

    def no_workers(self, *args, **kwargs):
        raise TimeoutError("No valid workers found")
    monkeypatch.setattr(distributed.Client, "scatter", no_workers)
    monkeypatch.setattr(distributed.Client, "close",
                        lambda self, *a, **k: closed.append(1) or real_close(self, *a, **k))
    with pytest.raises(RuntimeError, match=rf"^the Dask cluster at "
                                           rf"{cluster.scheduler_address} took no copy of "
                                           rf"the sweep's shared data \(has it a worker\?\): "
                                           rf"TimeoutError: No valid workers found$"):
        with Sweep(scheduler=cluster.scheduler_address, shared=[1, 2]):
            pass
    assert closed


def test_a_failed_job_on_dask_is_reported_and_the_others_finish(cluster):
    jobs = [Job(f"config-{x}", _work.fails_on, (x, 2)) for x in range(5)]
    with pytest.raises(SweepError) as caught:
        run_jobs(jobs, scheduler=cluster.scheduler_address)
    assert [f.label for f in caught.value.failures] == ["config-2"]
    assert caught.value.results == [0, 1, None, 9, 16]


def test_a_worker_sees_the_environment_of_the_sweep_not_of_its_server(monkeypatch):
    """The forkserver starts once; a cache folder set after it (a test's, a user's) must
    still reach the jobs. Seen to fail: the second sweep's jobs saw the first value."""
    monkeypatch.setenv("TANGENT_UNIT_CACHE", "/first")
    jobs = [Job(f"job {x}", _work.environment, ("TANGENT_UNIT_CACHE",)) for x in range(4)]
    assert run_jobs(jobs, workers=2) == ["/first"] * 4
    monkeypatch.setenv("TANGENT_UNIT_CACHE", "/second")
    assert run_jobs(jobs, workers=2) == ["/second"] * 4
    monkeypatch.delenv("TANGENT_UNIT_CACHE")
    assert run_jobs(jobs, workers=2) == [None] * 4
