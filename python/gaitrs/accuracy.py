"""Tracked poses against the truth of a synthetic sequence (``truth.csv``), per joint.

Frames count where the truth says ``visible`` (the whole body in view) and a pose was found;
errors are split into the near side (the one the camera sees: right when facing +1) and the
far side.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gaitrs.errors import InvalidInputError
from gaitrs.plots import JOINTS
from gaitrs.posecsv import PoseRow

__all__ = ["JointErrors", "joint_errors"]


@dataclass(frozen=True)
class JointErrors:
    """Absolute errors against the truth.

    Attributes:
        frames: how many frames were compared.
        near, far: per joint (``hip`` … ``elbow``), the absolute angle error of each frame, degrees.
        pelvis: the pelvis position error of each frame, pixels.
    """

    frames: int
    near: dict[str, np.ndarray]
    far: dict[str, np.ndarray]
    pelvis: np.ndarray

    def table(self) -> str:
        """Mean absolute errors as a small text table, one joint a line."""
        lines = [f"  {'joint':<9}{'near':>7}{'far':>7}   (mean absolute error, degrees, {self.frames} frames)"]
        lines += [f"  {j:<9}{self.near[j].mean():6.1f}°{self.far[j].mean():6.1f}°" for j in JOINTS]
        lines.append(f"  {'pelvis':<9}{self.pelvis.mean():5.1f} px")
        return "\n".join(lines)


def joint_errors(estimate: Sequence[PoseRow], truth: Sequence[PoseRow], direction: int) -> JointErrors:
    """Compare ``estimate`` with ``truth`` (rows of ``pose.csv``, matched by frame) for a walker
    facing ``direction``; raises InvalidInputError when no frame can be compared."""
    truths = {row.frame: row.pose for row in truth if row.status == "visible" and row.pose is not None}
    pairs = [(row.pose, truths[row.frame]) for row in estimate if row.pose is not None and row.frame in truths]
    if not pairs:
        raise InvalidInputError("no frame has both a tracked pose and a visible true one")
    near, far = ("_r", "_l") if direction > 0 else ("_l", "_r")

    def errors(name: str) -> np.ndarray:
        return np.array([abs(getattr(found, name) - getattr(true, name)) for found, true in pairs])

    pelvis = np.array([np.hypot(found.x - true.x, found.y - true.y) for found, true in pairs])
    return JointErrors(len(pairs), {j: errors(j + near) for j in JOINTS}, {j: errors(j + far) for j in JOINTS}, pelvis)
