"""Walking passes: the stretches of a sequence in which one person crosses the view one way.

A pass is a maximal run of frames with a pose (gaps of up to :data:`MAX_GAP_S` seconds without
one do not end it), split where the motion reverses. The motion is the sign of the pelvis's
x velocity, taken over :data:`VELOCITY_WINDOW_S` seconds on the frames whose silhouette lies
wholly inside the image (one cut by the border moves with what is in view, not with the
person); below :data:`MOVING_SPEED` statures per second the person counts as standing, and a
run that reverses after standing still is split halfway through the stand. The angle ranges,
too, are taken over the whole-silhouette frames (over all posed ones where there are none). The motion is *not* the facing: someone walking backward moves one
way and faces the other, and the facing is what the tracker found from the image.

>>> from gaitrs import Pose
>>> from gaitrs.results import FrameRecord
>>> records = [FrameRecord(i, i / 25, Pose(100 + 4 * min(i, 40 - i), 150), 0.1, "tracked", 1) for i in range(41)]
>>> [(p.first, p.last, p.motion, p.facing) for p in find_passes(records, fps=25, stature=100)]
[(0, 19, 1, 1), (20, 40, -1, 1)]
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gaitrs._native import JOINT_NAMES
from gaitrs.results import FrameRecord

__all__ = ["MAX_GAP_S", "MOVING_SPEED", "RANGE_PERCENTILES", "VELOCITY_WINDOW_S", "WalkingPass", "find_passes"]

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
            whole-silhouette frames.
    """

    first: int
    last: int
    motion: int
    facing: int
    facing_share: float
    statuses: dict[str, int]
    partial: int
    angle_ranges: dict[str, tuple[float, float]]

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
        }


def _runs(records: Sequence[FrameRecord], max_gap: int) -> list[tuple[int, int]]:
    """(first, last) positions of the runs of posed records, bridging gaps up to ``max_gap``."""
    posed = [i for i, record in enumerate(records) if record.pose is not None]
    runs: list[tuple[int, int]] = []
    for position in posed:
        if runs and position - runs[-1][1] <= max_gap + 1:
            runs[-1] = (runs[-1][0], position)
        else:
            runs.append((position, position))
    return runs


def _velocities(times: np.ndarray, xs: np.ndarray) -> np.ndarray:
    """The x velocity at each time over :data:`VELOCITY_WINDOW_S`, centred, clipped to the run."""
    half = VELOCITY_WINDOW_S / 2
    before = np.maximum(times - half, times[0])
    after = np.minimum(times + half, times[-1])
    span = after - before
    moved = np.interp(after, times, xs) - np.interp(before, times, xs)
    return np.divide(moved, span, out=np.zeros_like(xs), where=span > 0)


def _motions(run: Sequence[FrameRecord], moving: float) -> list[tuple[int, int]]:
    """(position in ``run``, motion sign) of each posed record: 0 when standing, or when cut
    by the border (its speed is then unknown)."""
    whole = [(i, r) for i, r in enumerate(run) if r.pose is not None and not r.partial]
    signs = {}
    if whole:
        times = np.array([r.time_s for _, r in whole])
        xs = np.array([r.pose.x for _, r in whole])
        for (i, _), v in zip(whole, _velocities(times, xs)):
            signs[i] = int(np.sign(v)) if abs(v) >= moving else 0
    return [(i, signs.get(i, 0)) for i, r in enumerate(run) if r.pose is not None]


def _split(motions: list[tuple[int, int]], length: int) -> list[tuple[int, int]]:
    """Split ``0 … length − 1`` where the motion reverses, halfway between the last frame moving
    one way and the first moving the other."""
    bounds, last = [0], None
    for position, sign in motions:
        if sign == 0:
            continue
        if last is not None and sign != last[1]:
            bounds.append((last[0] + position + 1) // 2)
        last = (position, sign)
    bounds.append(length)
    return [(a, b - 1) for a, b in zip(bounds, bounds[1:])]


def _describe(frames: Sequence[FrameRecord], motions: list[int]) -> WalkingPass:
    """A pass from its records and its posed frames' motion signs."""
    posed = [r for r in frames if r.pose is not None]
    whole = [r for r in posed if not r.partial] or posed
    moving = Counter(m for m in motions if m != 0)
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
    )


def find_passes(records: Sequence[FrameRecord], fps: float, stature: float) -> list[WalkingPass]:
    """The walking passes in ``records`` (consecutive frames, in order), for a person
    ``stature`` pixels tall filmed at ``fps`` frames per second."""
    passes = []
    for first, last in _runs(records, int(round(MAX_GAP_S * fps))):
        run = records[first : last + 1]
        motions = _motions(run, MOVING_SPEED * stature)
        for a, b in _split(motions, len(run)):
            inside = [(position, sign) for position, sign in motions if a <= position <= b]
            passes.append(_describe(run[inside[0][0] : inside[-1][0] + 1], [sign for _, sign in inside]))
    return passes
