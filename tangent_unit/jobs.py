"""Independent jobs (a place and route, a mutant's tests) run one after another, on local
worker processes, or on a Dask cluster, with the same results in the same order.

A sweep is a list of :class:`Job`: a module-level function (importable by name, so that a
worker process or a Dask worker can run it), its arguments and a label. :func:`run_jobs`
hands them to an executor:

- ``jobs=1`` and no scheduler: in this process, in order (what every command did before);
- ``jobs=N``: ``N`` local worker processes (``concurrent.futures``, started by
  ``forkserver``: no thread of this process is copied into them);
- ``scheduler="tcp://HOST:PORT"`` (or ``$TANGENT_UNIT_SCHEDULER``): a Dask cluster
  (``dask.distributed``, the kept engine: ``dask scheduler`` on one machine, ``dask worker
  tcp://HOST:PORT`` on each of the others, every one with this package installed).

Results come back in the jobs' order whatever order they finish in, so a sweep's output is
the serial run's. A worker that dies (killed, out of memory) costs the jobs it held a retry
(:data:`RETRIES`), not the sweep; a job that raises is reported with its label and the
error's last lines (:class:`SweepError`) after the others have finished. Ctrl-C cancels the
jobs not yet done; each job writes its results atomically (the caches do), so none is
half-written.
"""

import concurrent.futures
import multiprocessing
import os
import traceback
from typing import Callable, NamedTuple

__all__ = ["Job", "JobFailure", "SweepError", "SCHEDULER_ENV", "RETRIES", "run_jobs",
           "add_jobs_arguments", "executor_of", "default_jobs", "sweep_failed", "Sweep",
           "counted"]

#: The environment variable that names a Dask scheduler (as ``--scheduler`` does).
SCHEDULER_ENV = "TANGENT_UNIT_SCHEDULER"
#: How many times a job whose worker died is run again before it counts as failed.
RETRIES = 2

#: Seconds a Dask cluster may take to copy a sweep's shared object to its workers.
SCATTER_TIMEOUT_S = 30

#: No shared object (a :class:`Sweep`'s ``shared`` left out).
_NOTHING = object()


class Job(NamedTuple):
    """One job: ``function(*args, **kwargs)``; ``label`` names it in progress and errors
    (a configuration, a target, a seed)."""

    label: str
    function: Callable
    args: tuple = ()
    kwargs: dict = {}


class JobFailure(NamedTuple):
    """A job that raised (or whose worker died more than :data:`RETRIES` times)."""

    label: str
    error: str
    log: str


class SweepError(Exception):
    """Some jobs failed; the others finished. ``failures`` holds each failed job's
    :class:`JobFailure`, ``results`` every job's result in order (None for a failed one)."""

    def __init__(self, failures, results):
        self.failures, self.results = failures, results
        names = ", ".join(f.label for f in failures)
        super().__init__(f"{len(failures)} of {len(results)} jobs failed ({names}): "
                         f"{failures[0].error}")


def sweep_failed(error):
    """A command's message for a :class:`SweepError`: one line a failed job (its label and
    error), the first's log last."""
    lines = [str(error)] + [f"  {f.label}: {f.error}" for f in error.failures]
    return "\n".join(lines + ["  the first failure's log:",
                               *("    " + line for line in
                                 error.failures[0].log.rstrip().splitlines()[-12:])])


def default_jobs():
    """The machine's cores."""
    return os.cpu_count() or 1


def add_jobs_arguments(parser, *, default=None, why=""):
    """``--jobs N`` and ``--scheduler ADDRESS`` for a command that runs a sweep; ``default``
    the jobs at once where ``--jobs`` is not given (None: the machine's cores), ``why`` a
    few words on it for the help."""
    told = (f"the machine's cores, {default_jobs()}" if default is None
            else f"{default}{why}")
    parser.add_argument("--jobs", type=int, default=default, metavar="N",
                        help=f"independent jobs at once, on local worker processes (default: "
                             f"{told}; 1: one after another in this process)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help=f"run the jobs on this Dask cluster instead (`dask scheduler`, "
                             f"`dask worker`); default ${SCHEDULER_ENV} where it is set")


def executor_of(args):
    """``(jobs, scheduler)`` from :func:`add_jobs_arguments`'s arguments, checked.

    Raises
    ------
    ValueError
        ``--jobs`` below 1, or a scheduler address that is not ``tcp://HOST:PORT``.
    """
    jobs = default_jobs() if args.jobs is None else args.jobs
    if not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"--jobs must be at least 1, not {jobs}")
    scheduler = args.scheduler or os.environ.get(SCHEDULER_ENV) or None
    if scheduler is not None:
        _check_address(scheduler)
    return jobs, scheduler


def _check_address(address):
    host, _, port = address.removeprefix("tcp://").rpartition(":")
    if not address.startswith("tcp://") or not host or not port.isdigit():
        raise ValueError(f"the scheduler address must be tcp://HOST:PORT, not {address!r}")


def _log(error):
    return "".join(traceback.format_exception(error))[-4000:]


def _failure(job, error):
    text = str(error).strip().splitlines()
    return JobFailure(job.label, f"{type(error).__name__}: {text[-1] if text else ''}",
                      _log(error))


def counted(say):
    """A sweep's ``progress`` that tells ``say`` each finished job as ``"LABEL (k of n)"``,
    or None where ``say`` is None.

    >>> counted(print)(2, 5, Job("paper on ecp5-25k", len), None)
    paper on ecp5-25k (2 of 5)
    """
    if say is None:
        return None
    return lambda done, total, job, result: say(f"{job.label} ({done} of {total})")


def run_jobs(jobs, *, workers=1, scheduler=None, progress=None, retries=RETRIES):
    """Run every job; returns their results in the jobs' order (one batch of a
    :class:`Sweep` opened for it and closed after).

    Parameters
    ----------
    jobs : sequence of Job
    workers : int, local worker processes (1: in this process, in order)
    scheduler : str, a Dask scheduler's address (``tcp://HOST:PORT``): the cluster runs the
        jobs (``workers`` is then not used)
    progress : called with ``(done, total, job, result)`` after each job (``result`` None
        where it failed)
    retries : int, runs again of a job whose worker died

    Raises
    ------
    SweepError
        One or more jobs failed (the others ran to the end).
    KeyboardInterrupt
        The jobs not yet done were cancelled.
    """
    jobs = list(jobs)
    with Sweep(workers=1 if len(jobs) <= 1 else workers, scheduler=scheduler,
               retries=retries) as sweep:
        return sweep.run(jobs, progress=progress)


class Sweep:
    """Workers kept open over several batches of jobs, for a search whose next batch
    depends on the last one's results (``fit``'s candidate ROMs): a batch's jobs run at once,
    each worker keeps what it built (a judge of pictures), and the workers start once.

    Parameters
    ----------
    workers, scheduler, retries : as :func:`run_jobs`'s
    shared : an object every job receives as its first argument, sent to each worker once
        (a local worker's start; a Dask worker's copy, scattered to all of them) rather
        than with every job

    Use it as a context manager (``with Sweep(...) as sweep: sweep.run(jobs)``); leaving
    it stops the workers.
    """

    def __init__(self, *, workers=1, scheduler=None, retries=RETRIES, shared=_NOTHING):
        self.workers, self.scheduler, self.retries = workers, scheduler, retries
        self._shared = shared
        self._pool = None
        self._client = None
        self._shared_future = None

    def __enter__(self):
        if self.scheduler is not None:
            try:
                from distributed import Client
            except ImportError:
                raise RuntimeError("--scheduler needs dask.distributed: pip install "
                                   "'dask[distributed]'") from None
            self._client = Client(self.scheduler, timeout="30s")
            if self._shared is not _NOTHING:
                try:
                    # In a list: a list or dict of its own would be scattered item by item.
                    [self._shared_future] = self._client.scatter(
                        [self._shared], broadcast=True, timeout=SCATTER_TIMEOUT_S)
                except BaseException as error:
                    self.close()
                    if isinstance(error, Exception):
                        raise RuntimeError(f"the Dask cluster at {self.scheduler} took no copy "
                                           f"of the sweep's shared data (has it a worker?): "
                                           f"{type(error).__name__}: {error}") from None
                    raise
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def width(self):
        """How many jobs run at once: the local workers, or the cluster's worker threads
        (at least 1)."""
        if self._client is not None:
            return max(1, sum(self._client.nthreads().values()))
        return max(1, self.workers)

    def run(self, jobs, *, progress=None):
        """Every job of this batch; their results in the jobs' order (see
        :func:`run_jobs`)."""
        jobs = list(jobs)
        results = [None] * len(jobs)
        failures = {}
        tell = progress or (lambda done, total, job, result: None)
        if self.scheduler is not None and self._client is None:
            raise RuntimeError("a Sweep on a Dask scheduler runs its batches inside `with "
                               "Sweep(...) as sweep:`")
        if self._client is not None:
            _on_dask(self._client, jobs, results, failures, tell, self._shared_future)
        elif self.workers <= 1:
            for k, job in enumerate(jobs):
                try:
                    results[k] = job.function(*self._lead(), *job.args, **job.kwargs)
                except Exception as error:      # noqa: BLE001 (reported with the others)
                    failures[k] = _failure(job, error)
                tell(k + 1, len(jobs), job, results[k])
        else:
            self._on_processes(jobs, results, failures, tell)
        if failures:
            raise SweepError([failures[k] for k in sorted(failures)], results)
        return results

    def close(self):
        """Stop the workers (a sweep's last batch done, or cancelled)."""
        pool, self._pool = self._pool, None
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
        client, self._client = self._client, None
        if client is not None:
            client.close()

    def _lead(self):
        return () if self._shared is _NOTHING else (self._shared,)

    def _new_pool(self, workers):
        initializer, initargs = ((None, ()) if self._shared is _NOTHING
                                 else (_set_shared, (self._shared,)))
        return concurrent.futures.ProcessPoolExecutor(
            workers, mp_context=multiprocessing.get_context("forkserver"),
            initializer=initializer, initargs=initargs)

    def _on_processes(self, jobs, results, failures, tell):
        """The pool. Where a worker dies the pool breaks and every job it had not finished
        is charged a try (which of them killed it cannot be told) and run again on a fresh
        pool; a job charged ``retries`` times runs alone in a pool of its own, where a break
        is its own doing: then it fails, and the others go on."""
        pending = dict(enumerate(jobs))
        tries = dict.fromkeys(pending, 0)
        done = [0]

        def finish(k, result=None, failure=None):
            results[k] = result
            if failure is not None:
                failures[k] = failure
            del pending[k]
            done[0] += 1
            tell(done[0], len(jobs), jobs[k], result)

        while pending:
            suspects = [k for k in pending if tries[k] >= self.retries]
            if suspects:
                for k in suspects:
                    alone = self._new_pool(1)
                    self._one_round(alone, {k: pending[k]}, tries, finish, alone=True)
                continue
            if self._pool is not None and getattr(self._pool, "_broken", False):
                # A worker died between batches, holding no job: a fresh pool, no try
                # charged.
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = None
            if self._pool is None:
                self._pool = self._new_pool(self.workers)
            if self._one_round(self._pool, dict(pending), tries, finish, alone=False):
                self._pool = None           # broken: the next round starts a fresh one

    def _one_round(self, pool, round_jobs, tries, finish, *, alone):
        """``round_jobs`` on ``pool``; a job whose pool broke is charged a try and left
        pending, unless it ran ``alone``: then it fails. Returns whether the pool broke (it
        is then shut down); a pool that ran ``alone`` is shut down too."""
        broken = False
        try:
            env = _environment()
            futures = {}
            for k, job in round_jobs.items():
                try:
                    futures[pool.submit(_call, job.function, job.args, job.kwargs, env,
                                        self._shared is not _NOTHING)] = k
                except concurrent.futures.process.BrokenProcessPool:
                    # The pool broke before this job was in it: the jobs already in it
                    # are charged below, this one runs in the next round uncharged.
                    broken = True
                    break
            for future in concurrent.futures.as_completed(futures):
                k = futures[future]
                try:
                    result = future.result()
                except concurrent.futures.process.BrokenProcessPool as error:
                    broken = True
                    tries[k] += 1
                    if alone:
                        finish(k, failure=JobFailure(round_jobs[k].label, f"its worker died "
                                                     f"{tries[k]} times", _log(error)))
                    continue
                except Exception as error:      # noqa: BLE001 (reported with the others)
                    finish(k, failure=_failure(round_jobs[k], error))
                    continue
                finish(k, result)
        except BaseException:
            processes = list((getattr(pool, "_processes", None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            _stop(processes)
            if pool is self._pool:
                self._pool = None
            raise
        if broken or alone:
            pool.shutdown(wait=not broken, cancel_futures=True)
        return broken


#: The environment variables a job sees as they are in the process that made the sweep (the
#: caches' folders, the scheduler): a forkserver's workers would otherwise see them as they
#: were when the server started.
_ENV_PREFIX = "TANGENT_UNIT_"


def _environment():
    return {k: v for k, v in os.environ.items() if k.startswith(_ENV_PREFIX)}


#: A local worker's copy of its sweep's shared object (:func:`_set_shared`).
_SHARED = [_NOTHING]


def _set_shared(shared):
    _SHARED[0] = shared


def _call(function, args, kwargs, env=None, shared=False):
    if env is not None:
        for name in [k for k in os.environ if k.startswith(_ENV_PREFIX) and k not in env]:
            del os.environ[name]
        os.environ.update(env)
    if shared:
        return function(_SHARED[0], *args, **kwargs)
    return function(*args, **kwargs)


def _call_with(shared, function, args, kwargs):
    """A Dask task of a sweep with a shared object (the worker's copy of it, ``shared``)."""
    return function(shared, *args, **kwargs)


def _stop(processes):
    """Stop a pool's worker processes at once (Ctrl-C: what they run is cancelled)."""
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(5)


def _on_dask(client, jobs, results, failures, tell, shared=None):
    """The jobs on a Dask cluster: each a task (``pure=False``: run, not deduplicated). The
    scheduler itself runs again the tasks of a worker that died (up to its
    ``distributed.scheduler.allowed-failures``, 3 by default; then the job fails with
    ``KilledWorker``); :data:`RETRIES` is the local pool's count. A job that raises is not run
    again: it would raise again. Each task gets Dask's own unique key (``pure=False``), so
    two sweeps of the same jobs never share a result. ``shared``: the scattered future of
    the sweep's shared object, or None."""
    from distributed import as_completed
    if shared is None:
        futures = {client.submit(_call, job.function, job.args, job.kwargs, pure=False): k
                   for k, job in enumerate(jobs)}
    else:
        futures = {client.submit(_call_with, shared, job.function, job.args, job.kwargs,
                                 pure=False): k
                   for k, job in enumerate(jobs)}
    done = 0
    try:
        for future in as_completed(futures):
            k = futures[future]
            try:
                results[k] = future.result()
            except Exception as error:      # noqa: BLE001 (reported with the others)
                failures[k] = _failure(jobs[k], error)
            done += 1
            tell(done, len(jobs), jobs[k], results[k])
    except BaseException:
        client.cancel(list(futures))
        raise
