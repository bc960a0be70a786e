"""Seconds per stage of a job, on the clock and of CPU.

A stage's *wall* seconds are the time it took; its *CPU* seconds are what the thread running it
used (``time.thread_time``), which other work on the machine hardly changes: the figure to
compare runs by on a shared machine. Work a stage hands to threads of its own (OpenCV's and
FFmpeg's pools) is not in its CPU seconds; :meth:`StageTimes.timing` with ``process=True`` takes
the whole process's instead, for a stage that runs alone.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterable, Iterator

__all__ = ["StageTimes"]


class StageTimes:
    """Wall and CPU seconds of each of ``stages``, added to from any thread."""

    def __init__(self, stages: Iterable[str]) -> None:
        stages = tuple(stages)
        self.wall = dict.fromkeys(stages, 0.0)
        self.cpu = dict.fromkeys(stages, 0.0)

    def add(self, stage: str, wall: float, cpu: float) -> None:
        """Add ``wall`` and ``cpu`` seconds to ``stage``."""
        self.wall[stage] += wall
        self.cpu[stage] += cpu

    @contextlib.contextmanager
    def timing(self, stage: str, process: bool = False) -> Iterator[None]:
        """Add the time the body takes to ``stage``: this thread's CPU, or the process's."""
        cpu_clock = time.process_time if process else time.thread_time
        wall, cpu = time.perf_counter(), cpu_clock()
        try:
            yield
        finally:
            self.add(stage, time.perf_counter() - wall, cpu_clock() - cpu)
