"""A tracked sequence (rows of ``pose.csv``) split into passes and turned into gait cycles.

A pass is a run of consecutive frames with a pose; a frame without one (no person seen) ends it.
Each pass's cycles are found from its own hip curves (:mod:`.cycles`), so a walker who leaves the
image and comes back gives two passes and the cycles of both.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gaitrs.posecsv import PoseRow
from gaitrs.recognition.cycles import CYCLE_SAMPLES, GaitParameters, cycle_events, gait_parameters, resample_cycles

__all__ = ["DYNAMIC_JOINTS", "Pass", "pass_cycles", "split_passes"]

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


def split_passes(rows: Sequence[PoseRow]) -> list[Pass]:
    """The passes of a tracked sequence: runs of consecutive frames with a pose, at least
    :data:`MIN_PASS_FRAMES` long."""
    runs: list[list[PoseRow]] = [[]]
    for row in rows:
        if row.pose is None:
            runs.append([])
        else:
            runs[-1].append(row)
    passes = []
    for run in runs:
        if len(run) >= MIN_PASS_FRAMES:
            times = np.array([row.time_s for row in run])
            x = np.array([row.pose.x for row in run])
            angles = np.array([[getattr(row.pose, name) for name in DYNAMIC_JOINTS] for row in run])
            passes.append(Pass(times, x, angles))
    return passes


def pass_cycles(
    walk: Pass, scale_m_per_px: float | None = None, samples: int = CYCLE_SAMPLES
) -> tuple[np.ndarray, GaitParameters | None]:
    """One pass's cycles (cycles × samples × joints, phase-aligned) and its gait parameters
    (``None`` when it holds no whole cycle)."""
    hip_l, hip_r = walk.angles[:, DYNAMIC_JOINTS.index("hip_l")], walk.angles[:, DYNAMIC_JOINTS.index("hip_r")]
    events = cycle_events(walk.times, hip_l, hip_r)
    cycles = resample_cycles(walk.times, walk.angles, events, samples)
    return cycles, gait_parameters(walk.times, walk.x, events, scale_m_per_px)
