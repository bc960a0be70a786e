"""A tracked sequence (rows of ``pose.csv``) split into passes and turned into gait cycles.

A pass is given by its first and last frame (``summary.json``'s passes, which ``gaitrs track``
splits where the walker turns round), frames without a pose inside it bridged by linear
interpolation; without those, a pass is a run of consecutive frames with a pose.
Each pass's cycles are found from its own hip curves (:mod:`.cycles`), after the frames where the
tracker slipped are bridged (:mod:`.slips`), so a walker who leaves the image and comes back gives
two passes and the cycles of both.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gaitrs.posecsv import PoseRow
from gaitrs.recognition.cycles import (
    CYCLE_SAMPLES,
    GaitParameters,
    cycle_events,
    gait_parameters,
    period,
    resample_cycles,
)
from gaitrs.recognition.slips import bridge, slipped_frames

__all__ = ["DYNAMIC_JOINTS", "Pass", "bridged_angles", "pass_cycles", "pass_period", "split_passes"]

DYNAMIC_JOINTS: tuple[str, ...] = ("hip_l", "knee_l", "hip_r", "knee_r")
"""The joint angles whose cycles are the dynamic features: thigh and knee, both sides (Sec. 6.4)."""

MIN_PASS_FRAMES = 8
"""A run of tracked frames shorter than this is not a pass: no cycle fits in it."""


@dataclass(frozen=True)
class Pass:
    """One pass: the frames' times (s), pelvis x (px) and the :data:`DYNAMIC_JOINTS` angles (deg,
    frames × joints)."""

    times: np.ndarray
    x: np.ndarray
    angles: np.ndarray


def _pass(rows: Sequence[PoseRow]) -> Pass | None:
    """The pass over ``rows`` (consecutive frames), frames without a pose interpolated; ``None``
    when fewer than :data:`MIN_PASS_FRAMES` have one."""
    posed = [row for row in rows if row.pose is not None]
    if len(posed) < MIN_PASS_FRAMES:
        return None
    first, last = rows.index(posed[0]), rows.index(posed[-1])
    times = np.array([row.time_s for row in rows[first : last + 1]])
    known = np.array([row.time_s for row in posed])
    values = np.array([[row.pose.x, *(getattr(row.pose, name) for name in DYNAMIC_JOINTS)] for row in posed])
    filled = np.stack([np.interp(times, known, values[:, j]) for j in range(values.shape[1])], axis=1)
    return Pass(times, filled[:, 0], filled[:, 1:])


def split_passes(rows: Sequence[PoseRow], frames: Sequence[tuple[int, int]] | None = None) -> list[Pass]:
    """The passes of a tracked sequence: those whose (first, last) ``frames`` are given, else the
    runs of consecutive frames with a pose; each with at least :data:`MIN_PASS_FRAMES` posed."""
    if frames is not None:
        spans = [[row for row in rows if first <= row.frame <= last] for first, last in frames]
    else:
        spans = [[]]
        for row in rows:
            if row.pose is None:
                spans.append([])
            else:
                spans[-1].append(row)
    return [walk for walk in map(_pass, spans) if walk is not None]


def pass_period(walk: Pass) -> float | None:
    """The pass's gait period (s), from its :data:`DYNAMIC_JOINTS` curves and the right-minus-left
    differences of hip and knee together (:func:`.cycles.period`). A knee's double bump puts a
    peak at half the period in its autocorrelation; a difference of the two legs, half a cycle
    apart, holds only odd harmonics and is anticorrelated there, which offsets it. On 400 passes
    of synthetic galleries (320 through ``gaitrs track``), these six curves missed the period by
    more than 5 % once, the hip difference alone 11 times; the four curves alone also once, but
    found half the period of a short pass whose thighs the tracker had lost."""
    right = [DYNAMIC_JOINTS.index(name) for name in ("hip_r", "knee_r")]
    left = [DYNAMIC_JOINTS.index(name) for name in ("hip_l", "knee_l")]
    return period(walk.times, np.hstack([walk.angles, walk.angles[:, right] - walk.angles[:, left]]))


def bridged_angles(walk: Pass, period_s: float | None = None) -> np.ndarray:
    """The pass's angles with the frames where the tracker slipped bridged (:mod:`.slips`);
    ``period_s`` defaults to :func:`pass_period`."""
    estimate = pass_period(walk) if period_s is None else period_s
    if estimate is None:
        return walk.angles
    return bridge(walk.times, walk.angles, slipped_frames(walk.times, walk.angles, estimate), estimate)


def pass_cycles(
    walk: Pass, scale_m_per_px: float | None = None, samples: int = CYCLE_SAMPLES
) -> tuple[np.ndarray, GaitParameters | None]:
    """One pass's cycles (cycles × samples × joints, phase-aligned, slips bridged) and its gait
    parameters (``None`` when it holds no whole cycle)."""
    estimate = pass_period(walk)
    angles = bridged_angles(walk, estimate)
    hip_l, hip_r = angles[:, DYNAMIC_JOINTS.index("hip_l")], angles[:, DYNAMIC_JOINTS.index("hip_r")]
    events = cycle_events(walk.times, hip_l, hip_r, estimate) if estimate is not None else np.empty(0)
    cycles = resample_cycles(walk.times, angles, events, samples)
    return cycles, gait_parameters(walk.times, walk.x, events, scale_m_per_px)
