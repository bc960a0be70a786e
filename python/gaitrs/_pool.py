"""Where ``gaitrs batch`` runs its jobs: a pool of local worker processes, or a Dask cluster.

:func:`track_one` is one job: one input tracked by :func:`gaitrs.track_video`, any error turned
into a ``failed`` :class:`Outcome` so that one input never stops the others.

:func:`run_local` keeps at most ``workers`` jobs in flight in spawned processes, each tracking
one input at a time with one :class:`gaitrs.Tracker`. The Rust side runs each call on the
caller's thread with the GIL released (the build fit alone, once per input, adds a second for
a few hundredths of a second while the tracker waits for it). With fewer workers than cores a
process runs the pipeline's own threads (decode and segmentation ahead of tracking, the overlay
behind, :mod:`gaitrs._threads`); with as many, its stages in turn (:mod:`gaitrs.batch` sets
``TrackOptions.threaded``). OpenCV's threads are limited to the process's share of the cores
(:func:`opencv_threads`), so that the workers do not oversubscribe the machine. A job that kills
its process (a crash in a decoder) breaks the pool: the jobs then in flight are run again, one
at a time, and the one that kills its process alone is ``failed``. Ctrl-C interrupts the
running jobs (each leaves its output folder as it was) and raises :class:`KeyboardInterrupt`.

:func:`run_on_cluster` submits the same jobs to a ``dask.distributed`` scheduler; Dask itself
retries a job whose worker died, and reports it failed when it keeps dying.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, replace
from pathlib import Path

from gaitrs._quiet import silence_opencv
from gaitrs.errors import GaitrsError
from gaitrs.pipeline import TrackOptions, track_video

__all__ = ["Job", "Outcome", "connect", "cores", "opencv_threads", "run_local", "run_on_cluster", "track_one"]

Report = Callable[[int, "Outcome"], None]
"""Called with a job's number and outcome as each job ends."""

DIED = "its worker process died while tracking it"
"""A ``failed`` outcome's message when the job killed its process."""


@dataclass(frozen=True)
class Job:
    """One input to track into ``output`` (absolute paths, which a cluster's workers must see
    too) with ``options``."""

    input: Path
    output: Path
    options: TrackOptions = TrackOptions()


@dataclass(frozen=True)
class Outcome:
    """How a job ended: ``status`` (``done``, ``failed``, ``interrupted``; :mod:`gaitrs.batch`
    adds ``skipped`` and ``not run``), frames tracked, seconds taken, and the error or the
    warnings in one line."""

    status: str
    frames: int | None = None
    seconds: float | None = None
    message: str = ""


def _one_line(error: BaseException, about: Path | None = None) -> str:
    """``error`` in one line, without the leading ``about: `` gaitrs's errors start with."""
    text = " ".join(str(error).split())
    if about is not None:
        text = text.removeprefix(f"{about}: ")
    return text if isinstance(error, (GaitrsError, OSError)) else f"{type(error).__name__}: {text}"


def track_one(job: Job) -> Outcome:
    """Track ``job.input`` into ``job.output``: ``done`` with the frames, the seconds and the
    warnings; ``failed`` with the error; ``interrupted`` after Ctrl-C (nothing kept)."""
    silence_opencv()  # as gaitrs track, also on a Dask worker: the error says what happened
    began = time.perf_counter()
    try:
        result = track_video(job.input, job.output, job.options)
    except KeyboardInterrupt:
        return Outcome("interrupted")
    except Exception as error:  # a failing input is reported, never stops the batch
        return Outcome("failed", None, round(time.perf_counter() - began, 3), _one_line(error, job.input))
    summary = result.summary
    return Outcome("done", summary["frames"], summary["seconds"]["total"], "; ".join(result.warnings))


def cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def opencv_threads(workers: int) -> int:
    """OpenCV threads per worker: its share of the cores, at least one."""
    return max(1, cores() // workers)


_busy = False
"""In a worker: whether a job is running (then Ctrl-C interrupts it, once)."""

_stop = None
"""In a worker: the pool's event set on Ctrl-C, after which no job is started."""


def _interrupt_job(signum: int, frame: object) -> None:
    global _busy
    if _busy:
        _busy = False
        raise KeyboardInterrupt


def _start_worker(threads: int, stop: object) -> None:
    global _stop
    import cv2

    cv2.setNumThreads(threads)
    _stop = stop
    signal.signal(signal.SIGINT, _interrupt_job)


def _pooled(function: Callable[[Job], Outcome], job: Job) -> Outcome:
    """Run ``function(job)`` in a worker, interruptible by Ctrl-C while it runs; not at all
    once the pool is stopping."""
    global _busy
    _busy = True
    try:
        return Outcome("interrupted") if _stop is not None and _stop.is_set() else function(job)
    finally:
        _busy = False


def _outcome(future: Future) -> Outcome:
    """A finished future's outcome; raises :class:`BrokenProcessPool` if its process died."""
    try:
        return future.result()
    except KeyboardInterrupt:
        return Outcome("interrupted")


def _submit(pool: ProcessPoolExecutor, function: Callable[[Job], Outcome], job: Job) -> Future:
    """``pool.submit``, with Ctrl-C ignored meanwhile, so that a worker process it starts
    ignores Ctrl-C until :func:`_start_worker` has set it up (a process whose start it kills
    would break the pool, which then kills the others, mid-job)."""
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        return pool.submit(_pooled, function, job)
    finally:
        signal.signal(signal.SIGINT, previous)


def _stop_workers(stop: object, workers: set) -> None:
    """After Ctrl-C: no job is to start, and the running ones stop (the signal is sent on
    too, as it may have reached this process only)."""
    stop.set()
    for worker in workers:
        with contextlib.suppress(ProcessLookupError):
            os.kill(worker.pid, signal.SIGINT)


def _run_pool(jobs: dict[int, Job], todo: deque[int], workers: int, report: Report,
              function: Callable[[Job], Outcome], tail_threaded: bool = False) -> list[int]:
    """Run the jobs numbered in ``todo`` (taking them off it) in a fresh pool of ``workers``
    processes, the last ``workers`` of them threaded if ``tail_threaded`` (:func:`run_local`);
    the jobs in flight when the pool broke, if it did."""
    before = set(multiprocessing.active_children())
    context = multiprocessing.get_context("spawn")
    stop = context.Event()
    with ProcessPoolExecutor(workers, context, _start_worker, (opencv_threads(workers), stop)) as pool:
        running: dict[Future, int] = {}
        try:
            while todo or running:
                while todo and len(running) < workers:
                    number = todo.popleft()
                    job = jobs[number]
                    if tail_threaded and len(todo) < workers:  # a worker will be idle before it ends
                        job = replace(job, options=replace(job.options, threaded=True))
                    running[_submit(pool, function, job)] = number
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                lost = []
                for future in finished:
                    number = running.pop(future)
                    try:
                        report(number, _outcome(future))
                    except BrokenProcessPool:
                        lost.append(number)
                if lost:
                    return lost + list(running.values())
        except KeyboardInterrupt:
            _stop_workers(stop, set(multiprocessing.active_children()) - before)
            for future, number in running.items():
                with contextlib.suppress(BrokenProcessPool):
                    report(number, _outcome(future))
            raise
    return []


def run_local(jobs: dict[int, Job], workers: int, report: Report, function: Callable[[Job], Outcome] = track_one,
              tail_threaded: bool = False) -> None:
    """Run ``function`` on every job in a pool of ``workers`` processes (see the module doc),
    calling ``report`` as each ends. With ``tail_threaded``, a job started while fewer than
    ``workers`` wait runs its stages in threads whatever its options say: some worker will run
    out of jobs before it ends, and its core is then the job's (a 1,500-frame video beside a
    150-frame one: 5.7–5.8 s so, 7.3–7.5 s with both in turn)."""
    todo, suspects = deque(jobs), deque()
    while todo or suspects:
        if suspects:
            number = suspects.popleft()
            if _run_pool(jobs, deque([number]), 1, report, function, tail_threaded):
                report(number, Outcome("failed", message=DIED))
        else:
            suspects.extend(_run_pool(jobs, todo, workers, report, function, tail_threaded))


def connect(address: str):
    """A ``distributed.Client`` of the Dask scheduler at ``address``; raises
    :class:`gaitrs.GaitrsError` when Dask is not installed or the scheduler cannot be reached."""
    try:
        import distributed
    except ImportError:
        raise GaitrsError(
            "--scheduler needs Dask's distributed scheduler, which is not installed: pip install 'gaitrs[cluster]'"
        ) from None
    try:
        return distributed.Client(address, timeout=30)
    except (OSError, ValueError) as error:
        raise GaitrsError(f"cannot reach the Dask scheduler at {address}: {error}") from None


def run_on_cluster(jobs: dict[int, Job], client, report: Report) -> None:
    """Run :func:`track_one` on every job on the Dask cluster of ``client`` (:func:`connect`),
    calling ``report`` as each ends; closes the client."""
    from distributed import as_completed

    with client:
        futures = {client.submit(track_one, job, pure=False): number for number, job in jobs.items()}
        try:
            for future in as_completed(futures):
                try:
                    outcome = future.result()
                except Exception as error:  # the job's worker kept dying (KilledWorker), or the like
                    outcome = Outcome("failed", message=f"on the cluster: {_one_line(error)}")
                report(futures[future], outcome)
        except KeyboardInterrupt:
            client.cancel(list(futures))
            raise
