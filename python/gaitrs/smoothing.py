"""The joint-angle curves low-pass filtered, as gait laboratories filter marker trajectories.

A frame's fit carries noise from its silhouette, and a re-initialized frame can jump by tens of
degrees from its neighbours; human joints turn smoothly, with next to nothing above 6 Hz in
walking (Winter, *Biomechanics and Motor Control of Human Movement*, ch. 2). :class:`Smoother`
filters every pose field (the pelvis position and the ten angles) of each run of frames with a
zero-lag Butterworth low-pass (:data:`ORDER`, :data:`CUTOFF_HZ`), as Sports2D and OpenCap filter
their keypoints: in Rust (:func:`gaitrs._native.lowpass`), scipy's ``butter`` and
``sosfiltfilt`` to 1e-12 without scipy's second of import. A run is a stretch of consecutive
frames with a pose, one facing, and the walker seen whole or not
(:attr:`gaitrs.results.FrameRecord.seen_whole`): frames fitted to part of a body are not blended
into those fitted to all of it, and no curve is drawn across a gap or a turn.

Measured with benchmarks/track_accuracy.py ``--segment --fit-model --smooth HZ`` (24 synthetic
walkers rendered from real motion at 25 frames/s, near / far, mean absolute error in degrees):
unfiltered hip 0.87 / 1.05, knee 1.44 / 1.72, ankle 3.52 / 3.70, shoulder 2.36 / 4.24, elbow
3.16 / 4.75, pelvis 0.51 px; at 6 Hz 0.84 / 1.02, 1.39 / 1.66, 3.40 / 3.50, 2.29 / 4.16, 2.95 /
4.64, 0.47 px, every figure lower, and on the true silhouettes too (docs/manual.md). At 4 Hz these are
lower still, but on true silhouettes the near knee and ankle are not; at 3 Hz the knee's peaks
are cut (1.73 / 1.91°). 6 Hz is the field's usual cut-off for walking.

The records come one at a time and leave in order, each run held only until :data:`BLOCK`
frames past the context (:data:`CONTEXT_TIME_CONSTANTS`) have come: memory stays bounded however
long the run. Each block is filtered with that much of the run either side, beyond which the filter's
response has died away, so the curves equal the whole run's filtered at once (to 1e-6°,
tests/test_smoothing.py).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Iterator

import numpy as np

from gaitrs._native import JOINT_MOTION_RANGES, JOINT_NAMES, lowpass
from gaitrs.errors import InvalidInputError
from gaitrs.results import FrameRecord
from gaitrs.tracking import TrackedFrame

__all__ = ["BLOCK", "CONTEXT_TIME_CONSTANTS", "CUTOFF_HZ", "MIN_CUTOFF_HZ", "NYQUIST_SHARE", "ORDER", "Smoother",
           "check_cutoff", "smooth_records", "smooth_tracked"]

CUTOFF_HZ = 6.0
"""The low-pass's cut-off, Hz: biomechanics' usual choice for walking's joint angles."""

MIN_CUTOFF_HZ = 0.5
"""The lowest cut-off taken (but 0, none): half a walker's stride rate (0.8–1 strides a second),
below which the filter takes out the gait cycle itself (and holds 30 time constants, a minute
of frames, either side of a block)."""

ORDER = 4
"""The filter's order, run forward and backward (zero lag, the response squared)."""

NYQUIST_SHARE = 0.8
"""The cut-off must be under this fraction of half the frame rate: closer to it the filter
passes nearly everything, and at 12.5 frames/s a 6 Hz cut-off would filter nothing."""

CONTEXT_TIME_CONSTANTS = 30.0
"""How much of a run either side of a block is filtered with it, in time constants of the
filter's slowest mode, ``1 / (sin(π / (2 · ORDER)) · 2π · cutoff)`` seconds (69 ms at 6 Hz,
whatever the frame rate): over 30 its response dies away to e⁻³⁰, 1e-13 of its peak (2.1 s at
6 Hz)."""

BLOCK = 250
"""Frames of a run filtered at a time, past the context."""

_FIELDS = ("x", "y", *JOINT_NAMES)
_LOW = np.array([-math.inf, -math.inf, *(low for low, _ in JOINT_MOTION_RANGES)])
_HIGH = np.array([math.inf, math.inf, *(high for _, high in JOINT_MOTION_RANGES)])


def check_cutoff(cutoff: float) -> None:
    """Raise :class:`gaitrs.InvalidInputError` unless ``cutoff`` is 0 (no filter) or a
    frequency of at least :data:`MIN_CUTOFF_HZ`."""
    if not (cutoff == 0 or (math.isfinite(cutoff) and cutoff >= MIN_CUTOFF_HZ)):
        raise InvalidInputError(f"the smoothing cut-off must be 0 (none) or at least {MIN_CUTOFF_HZ:g} Hz (below it the "
                                f"filter takes out the gait cycle itself); got {cutoff}")


def _time_constant(cutoff: float) -> float:
    """Seconds: the time constant of a Butterworth low-pass's slowest mode at ``cutoff`` Hz (its
    poles nearest the imaginary axis, damped by ``sin(π / 2·ORDER)``)."""
    return 1 / (math.sin(math.pi / (2 * ORDER)) * 2 * math.pi * cutoff)


class Smoother:
    """Filters the records given to :meth:`add`, in order, of a video at ``fps`` frames per
    second with a cut-off of ``cutoff`` Hz; ``cutoff=0`` (or one too near half the frame rate,
    :data:`NYQUIST_SHARE`) passes them through as they are (:attr:`active` false).
    :meth:`add` and :meth:`finish` return the records ready, in order: each record comes out
    once, with its pose filtered and all else as it was. Raises
    :class:`gaitrs.InvalidInputError` for a cut-off that is not 0 or at least
    :data:`MIN_CUTOFF_HZ`."""

    def __init__(self, fps: float, cutoff: float = CUTOFF_HZ) -> None:
        check_cutoff(cutoff)
        self.active = cutoff > 0 and math.isfinite(fps) and cutoff < NYQUIST_SHARE * fps / 2
        self._fps, self._cutoff = fps, cutoff
        self._context = math.ceil(CONTEXT_TIME_CONSTANTS * _time_constant(cutoff) * fps) if self.active else 0
        self._run: list[FrameRecord] = []
        self._values: list[np.ndarray] = []
        self._emitted = 0  # of the run held: the first this many are context, already out

    def add(self, record: FrameRecord) -> list[FrameRecord]:
        """Take the next record; those ready to be written."""
        if not self.active:
            return [record]
        ready = [] if self._continues(record) else self.finish()
        if record.pose is None:
            return [*ready, record]
        self._run.append(record)
        self._values.append(np.array([getattr(record.pose, field) for field in _FIELDS]))
        if len(self._run) - self._emitted >= BLOCK + self._context:
            ready.extend(self._block())
        return ready

    def finish(self) -> list[FrameRecord]:
        """After the last record (or at the end of a run): the rest of the run, filtered."""
        if not self._run:
            return []
        ready = list(self._filtered(len(self._run)))
        self._run, self._values, self._emitted = [], [], 0
        return ready

    def _continues(self, record: FrameRecord) -> bool:
        """Whether ``record`` continues the run held (or there is none)."""
        if not self._run:
            return True
        last = self._run[-1]
        return (record.pose is not None and record.index == last.index + 1 and record.facing == last.facing
                and record.seen_whole == last.seen_whole)

    def _block(self) -> Iterator[FrameRecord]:
        """The next :data:`BLOCK` frames of the run, filtered with the context either side;
        the run held from the context before the next block on."""
        yield from self._filtered(self._emitted + BLOCK)
        drop = self._emitted - self._context
        if drop > 0:
            del self._run[:drop], self._values[:drop]
            self._emitted -= drop

    def _filtered(self, end: int) -> Iterator[FrameRecord]:
        """The held run's records from the first not yet out to ``end``, filtered with all of
        the run held (the context either side where there is one)."""
        smooth = np.clip(lowpass(np.array(self._values), ORDER, self._cutoff, self._fps), _LOW, _HIGH)
        for record, row in zip(self._run[self._emitted : end], smooth[self._emitted : end]):
            pose = record.pose.replace(**dict(zip(_FIELDS, map(float, row))))
            yield dataclasses.replace(record, pose=pose)
        self._emitted = end


def smooth_tracked(frames: Iterable[TrackedFrame], fps: float, cutoff: float = CUTOFF_HZ) -> list[TrackedFrame]:
    """:meth:`gaitrs.Tracker.track`'s results with their poses filtered as ``gaitrs track``
    writes them (:class:`Smoother`: runs split where the pose is missing, the facing changes or
    a frame is ``uncertain``), for frames at ``fps`` frames per second; status, S and facing as
    they were.

    >>> import gaitrs
    >>> frames = [gaitrs.TrackedFrame(i, gaitrs.Pose(100, 150, knee_r=30 + (i % 2) * 8), "tracked", 0.1, 1)
    ...           for i in range(40)]
    >>> [round(frame.pose.knee_r, 1) for frame in smooth_tracked(frames, fps=25)[18:22]]
    [34.0, 34.0, 34.0, 34.0]
    """
    records = (FrameRecord(frame.index, frame.index / fps, frame.pose, frame.score, frame.status, frame.direction)
               for frame in frames)
    return [TrackedFrame(record.index, record.pose, record.status, record.pef, record.facing)
            for record in smooth_records(records, fps, cutoff)]


def smooth_records(records: Iterable[FrameRecord], fps: float, cutoff: float = CUTOFF_HZ) -> list[FrameRecord]:
    """Every record of ``records`` through a :class:`Smoother` at once, in order."""
    smoother = Smoother(fps, cutoff)
    return [ready for record in records for ready in smoother.add(record)] + smoother.finish()
