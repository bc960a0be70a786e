"""Tracked poses against the truth of a synthetic sequence (``truth.csv``), per joint.

Frames count where the truth says ``visible`` (the whole body in view) and a pose was found;
errors are split into the near side (the one the camera sees: right when facing +1) and the
far side.

Left and right are scored as written: a tracker that draws the near leg on the far one is wrong
by the whole difference between the legs. Beside that, each frame says whether its legs (and
its arms) are *the wrong way round*: closer to the truth with the two sides exchanged than as
written, over the limb's angles (hip and knee for the legs, shoulder and elbow for the arms).
The errors *put right* take each frame's limbs the way round that is closer, which separates
the fit of the limbs from their identity (an oracle: no tracker could know it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gaitrs.errors import InvalidInputError
from gaitrs.plots import JOINTS
from gaitrs.posecsv import PoseRow

__all__ = ["IDENTITY_JOINTS", "JointErrors", "joint_errors"]

LEGS = ("hip", "knee", "ankle")
ARMS = ("shoulder", "elbow")

IDENTITY_JOINTS: dict[str, tuple[str, ...]] = {"legs": ("hip", "knee"), "arms": ("shoulder", "elbow")}
"""The angles a limb pair's identity is judged by: the ankle and the elbow's forearm follow
the limb, but the ankle's error (foot shape) would decide too many frames on its own."""


@dataclass(frozen=True)
class JointErrors:
    """Absolute errors against the truth.

    Attributes:
        frames: how many frames were compared.
        visible: how many frames the truth shows the whole walker in (``frames`` of them had a pose).
        near, far: per joint (``hip`` … ``elbow``), the absolute angle error of each frame, degrees.
        pelvis: the pelvis position error of each frame, pixels.
        legs_swapped, arms_swapped: per frame, whether the limbs are the wrong way round.
        near_put_right, far_put_right: the errors with each frame's legs and arms put the right
            way round.
    """

    frames: int
    visible: int
    near: dict[str, np.ndarray]
    far: dict[str, np.ndarray]
    pelvis: np.ndarray
    legs_swapped: np.ndarray
    arms_swapped: np.ndarray
    near_put_right: dict[str, np.ndarray]
    far_put_right: dict[str, np.ndarray]

    @property
    def coverage(self) -> float:
        """The share of the frames showing the whole walker that have a pose."""
        return self.frames / self.visible if self.visible else 0.0

    def table(self) -> str:
        """Mean absolute errors as a small text table, one joint a line."""
        lines = [f"  {'joint':<9}{'near':>7}{'far':>7}   (mean absolute error, degrees, {self.frames} frames)"]
        lines += [f"  {j:<9}{self.near[j].mean():6.1f}°{self.far[j].mean():6.1f}°" for j in JOINTS]
        lines.append(f"  {'pelvis':<9}{self.pelvis.mean():5.1f} px")
        lines.append(f"  legs the wrong way round in {100 * self.legs_swapped.mean():.0f} % of the frames, "
                     f"arms in {100 * self.arms_swapped.mean():.0f} %")
        return "\n".join(lines)


def _angles(pose: object, joints: Sequence[str], side: str) -> np.ndarray:
    return np.array([getattr(pose, f"{j}{side}") for j in joints])


def _wrapped(difference: np.ndarray) -> np.ndarray:
    """Angle differences brought into [-180, 180)."""
    return (difference + 180.0) % 360.0 - 180.0


def joint_errors(estimate: Sequence[PoseRow], truth: Sequence[PoseRow], direction: int) -> JointErrors:
    """Compare ``estimate`` with ``truth`` (rows of ``pose.csv``, matched by frame) for a walker
    facing ``direction``; raises InvalidInputError when no frame can be compared."""
    truths = {row.frame: row.pose for row in truth if row.status == "visible" and row.pose is not None}
    pairs = [(row.pose, truths[row.frame]) for row in estimate if row.pose is not None and row.frame in truths]
    if not pairs:
        raise InvalidInputError("no frame has both a tracked pose and a visible true one")
    near, far = ("_r", "_l") if direction > 0 else ("_l", "_r")
    found = {side: np.array([_angles(f, JOINTS, side) for f, _ in pairs]) for side in (near, far)}
    true = {side: np.array([_angles(t, JOINTS, side) for _, t in pairs]) for side in (near, far)}
    as_written = {side: np.abs(_wrapped(found[side] - true[side])) for side in (near, far)}
    exchanged = {near: np.abs(_wrapped(found[far] - true[near])), far: np.abs(_wrapped(found[near] - true[far]))}
    swapped, put_right = {}, {side: as_written[side].copy() for side in (near, far)}
    for limb, joints in (("legs", LEGS), ("arms", ARMS)):
        columns = [JOINTS.index(j) for j in joints]
        judged = [JOINTS.index(j) for j in IDENTITY_JOINTS[limb]]
        cost = sum(as_written[s][:, judged].sum(axis=1) for s in (near, far))
        cost_exchanged = sum(exchanged[s][:, judged].sum(axis=1) for s in (near, far))
        swapped[limb] = cost_exchanged < cost
        for side in (near, far):
            put_right[side][np.ix_(swapped[limb], columns)] = exchanged[side][np.ix_(swapped[limb], columns)]
    pelvis = np.array([np.hypot(f.x - t.x, f.y - t.y) for f, t in pairs])

    def by_joint(errors: np.ndarray) -> dict[str, np.ndarray]:
        return {j: errors[:, i] for i, j in enumerate(JOINTS)}

    return JointErrors(len(pairs), len(truths), by_joint(as_written[near]), by_joint(as_written[far]), pelvis,
                       swapped["legs"], swapped["arms"], by_joint(put_right[near]), by_joint(put_right[far]))
