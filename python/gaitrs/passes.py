"""Walking passes: the stretches of a sequence in which one person crosses the view one way.

A pass is a maximal run of frames with a pose (gaps of up to :data:`MAX_GAP_S` seconds without
one do not end it), split where the motion reverses. The motion is the sign of the pelvis's
x velocity, taken over :data:`VELOCITY_WINDOW_S` seconds on the frames whose silhouette lies
wholly inside the image (one cut by the border moves with what is in view, not with the
person); below :data:`MOVING_SPEED` statures per second the person counts as standing, and a
run that reverses after standing still is split halfway through the stand. The angle ranges
are taken over the frames where the walker is seen whole (:attr:`FrameRecord.seen_whole`: not
cut by the border, not marked ``uncertain``; over all posed ones where there are none). Each
pass also counts, per joint, its frames with the angle at an end of the joint's range of motion
(:data:`AT_LIMIT_TOLERANCE`): the tracker and the smoothing hold every angle within it, so an
angle there is where the fit wanted more than a person's joint can do, not a measurement. The
motion is *not* the facing: someone walking backward moves one way and faces the other, and the
facing is what the tracker found from the image.

>>> from gaitrs import Pose
>>> from gaitrs.results import FrameRecord
>>> records = [FrameRecord(i, i / 25, Pose(100 + 4 * min(i, 40 - i), 150), 0.1, "tracked", 1) for i in range(41)]
>>> [(p.first, p.last, p.motion, p.facing) for p in find_passes(records, fps=25, stature=100)]
[(0, 19, 1, 1), (20, 40, -1, 1)]
"""

from __future__ import annotations

from collections import Counter, deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from gaitrs._native import JOINT_MOTION_RANGES, JOINT_NAMES
from gaitrs.results import FrameRecord

__all__ = ["AT_LIMIT_TOLERANCE", "MAX_GAP_S", "MOVING_SPEED", "RANGE_PERCENTILES", "VELOCITY_WINDOW_S", "PassFinder",
           "WalkingPass", "at_limit", "find_passes", "motion_range"]

MAX_GAP_S = 0.2
"""A gap without a pose up to this long (a dropped silhouette) does not end a pass."""

VELOCITY_WINDOW_S = 0.5
"""The pelvis velocity is the x displacement over this window (centred, shortened at a run's
ends) divided by its length: long enough to average over a step's sway."""

MOVING_SPEED = 0.15
"""Statures per second below which a person counts as standing: walking, even backward, is
0.4–0.9 statures per second, a standing person's tracked pelvis jitters well under 0.05."""

RANGE_PERCENTILES = (5.0, 95.0)
"""A pass's angle ranges are these percentiles over its frames (robust to a few bad fits)."""

AT_LIMIT_TOLERANCE = 0.05
"""Degrees from an end of a joint's range of motion (``gaitrs._native.JOINT_MOTION_RANGES``:
hip −40…+125, knee −10…+150, ankle −50…+35, shoulder −60…+180, elbow −5…+150) within which its
angle counts as at that limit."""


def motion_range(name: str) -> tuple[float, float]:
    """Joint ``name``'s range of motion, degrees (``hip_l`` … ``elbow_r``)."""
    return JOINT_MOTION_RANGES[JOINT_NAMES.index(name)]


def at_limit(name: str, angle: float) -> bool:
    """Whether joint ``name``'s ``angle`` sits at an end of its range of motion."""
    low, high = motion_range(name)
    return angle <= low + AT_LIMIT_TOLERANCE or angle >= high - AT_LIMIT_TOLERANCE


@dataclass(frozen=True)
class WalkingPass:
    """One pass.

    Attributes:
        first, last: its first and last frame indices (inclusive).
        motion: +1 moving image right, -1 image left, 0 standing throughout.
        facing: the facing most of its frames were fitted in (+1 right, -1 left).
        facing_share: the fraction of its posed frames with that facing.
        statuses: frames per status (``tracked``, ``initialized``, ``recovered``, ``no person`` …).
        partial: how many of its posed frames have a silhouette cut by the image's border.
        angle_ranges: per joint, the :data:`RANGE_PERCENTILES` of its angle over the pass's
            frames where the walker is seen whole.
        at_limit: per joint with any, how many of its posed frames hold the angle at an end of
            the joint's range of motion (:func:`at_limit`).
        posed: how many of its frames have a pose.
    """

    first: int
    last: int
    motion: int
    facing: int
    facing_share: float
    statuses: dict[str, int]
    partial: int
    angle_ranges: dict[str, tuple[float, float]]
    at_limit: dict[str, int]
    posed: int

    def to_json(self) -> dict:
        """The pass as ``summary.json`` holds it."""
        return {
            "frames": [self.first, self.last],
            "motion": self.motion,
            "facing": self.facing,
            "facing_share": round(self.facing_share, 3),
            "statuses": self.statuses,
            "partial": self.partial,
            "angle_ranges": {name: list(bounds) for name, bounds in self.angle_ranges.items()},
            "at_limit": self.at_limit,
        }


def _describe(frames: Sequence[FrameRecord], moving: Counter[int]) -> WalkingPass:
    """A pass from its records (posed at both ends) and how many of its frames moved each way."""
    posed = [r for r in frames if r.pose is not None]
    whole = [r for r in posed if r.seen_whole] or posed
    facings = Counter(r.facing for r in posed if r.facing is not None)
    facing, count = facings.most_common(1)[0] if facings else (0, 0)
    ranges = {}
    for name in JOINT_NAMES:
        low, high = np.percentile([getattr(r.pose, name) for r in whole], RANGE_PERCENTILES)
        ranges[name] = (round(float(low), 1), round(float(high), 1))
    return WalkingPass(
        frames[0].index,
        frames[-1].index,
        moving.most_common(1)[0][0] if moving else 0,
        int(facing),
        count / len(posed),
        dict(Counter(r.status for r in frames)),
        sum(r.partial for r in posed),
        ranges,
        {name: n for name in JOINT_NAMES if (n := sum(at_limit(name, getattr(r.pose, name)) for r in posed))},
        len(posed),
    )


def _trimmed(frames: Sequence[FrameRecord]) -> Sequence[FrameRecord]:
    """``frames`` from the first with a pose to the last."""
    posed = [i for i, r in enumerate(frames) if r.pose is not None]
    return frames[posed[0] : posed[-1] + 1] if posed else frames[:0]


class PassFinder:
    """Finds the walking passes of a person ``stature`` pixels tall filmed at ``fps`` frames
    per second in records given one at a time, in order (:meth:`add`).

    A pass ends when the run of posed frames does (a gap over :data:`MAX_GAP_S`) or the motion
    reverses; the reversal is known :data:`VELOCITY_WINDOW_S` / 2 later, when the velocity at
    the first frame moving the other way is. Only the current pass's records (and the whole
    frames' positions of the last half window) are held: memory grows with a pass, not with the
    video. :meth:`finish` ends the last pass and returns them all.
    """

    def __init__(self, fps: float, stature: float) -> None:
        self.max_gap, self.moving = int(round(MAX_GAP_S * fps)), MOVING_SPEED * stature
        self.passes: list[WalkingPass] = []
        self._begin_run()

    @property
    def held(self) -> int:
        """How many records are held now."""
        return len(self._frames) + len(self._gap)

    def add(self, record: FrameRecord) -> None:
        """Take the next record."""
        if record.pose is None:
            if self._frames:
                self._gap.append(record)
                if len(self._gap) > self.max_gap:
                    self._end_run()
            return
        for bridged in self._gap:
            self._append(bridged)
        self._gap = []
        self._append(record)

    def finish(self) -> list[WalkingPass]:
        """Every pass found, in order, once the last record is in."""
        if self._frames:
            self._end_run()
        return self.passes

    def _begin_run(self) -> None:
        self._frames: list[FrameRecord] = []  # the current pass's records, from its first
        self._gap: list[FrameRecord] = []  # the records without a pose since the run's last posed one
        self._offset = self._count = 0  # the run positions of _frames[0] and of the next record
        self._whole: deque[tuple[float, float]] = deque()  # (time, x) of the whole frames velocities need
        self._start = 0.0  # the run's first whole frame's time
        self._waiting: deque[tuple[int, float]] = deque()  # (position, time) of whole frames yet to be signed
        self._last: tuple[int, int] | None = None  # (position, sign) of the last frame moving
        self._moving: Counter[int] = Counter()  # the current pass's frames moving each way

    def _append(self, record: FrameRecord) -> None:
        self._frames.append(record)
        if record.pose is not None and not record.partial:
            if not self._whole:
                self._start = record.time_s
            self._whole.append((record.time_s, record.pose.x))
            self._waiting.append((self._count, record.time_s))
            self._sign(ended=False)
        self._count += 1

    def _sign(self, ended: bool) -> None:
        """Sign the motion of each waiting frame whose window (:func:`_velocity`) is complete:
        its half window after it seen, or the run ``ended``."""
        half = VELOCITY_WINDOW_S / 2
        latest = self._whole[-1][0] if self._whole else 0.0
        while self._waiting and (ended or self._waiting[0][1] + half <= latest):
            position, time = self._waiting.popleft()
            v = _velocity(self._whole, max(time - half, self._start), min(time + half, latest))
            if abs(v) >= self.moving:
                self._signed(position, int(np.sign(v)))
            while len(self._whole) > 1 and self._waiting and self._whole[1][0] <= self._waiting[0][1] - half:
                self._whole.popleft()

    def _signed(self, position: int, sign: int) -> None:
        """The frame at run ``position`` moves ``sign``: where it reverses the last frame
        moving, the pass so far ends halfway between the two."""
        if self._last is not None and sign != self._last[1]:
            bound = (self._last[0] + position + 1) // 2 - self._offset
            self.passes.append(_describe(_trimmed(self._frames[:bound]), self._moving))
            self._frames, self._offset, self._moving = self._frames[bound:], self._offset + bound, Counter()
        self._moving[sign] += 1
        self._last = (position, sign)

    def _end_run(self) -> None:
        self._sign(ended=True)
        if frames := _trimmed(self._frames):
            self.passes.append(_describe(frames, self._moving))
        self._begin_run()


def _velocity(whole: Sequence[tuple[float, float]], before: float, after: float) -> float:
    """The x velocity between times ``before`` and ``after``, the x at each interpolated
    between the ``whole`` frames' (time, x); 0 over no time."""
    if after <= before:
        return 0.0
    times, xs = np.array(whole).T
    return float((np.interp(after, times, xs) - np.interp(before, times, xs)) / (after - before))


def find_passes(records: Iterable[FrameRecord], fps: float, stature: float) -> list[WalkingPass]:
    """The walking passes in ``records`` (consecutive frames, in order), for a person
    ``stature`` pixels tall filmed at ``fps`` frames per second."""
    finder = PassFinder(fps, stature)
    for record in records:
        finder.add(record)
    return finder.finish()
