"""The six key poses that initialize the tracker (Ning et al. 2004, Sec. 5.3).

``shared/method.md`` §5: the tracker evaluates the pose evaluation function for each key pose at
the detected position and direction, keeps the best and refines it; it does the same to recover
from a failure. The key poses are the centres of a k-means clustering (k = 6) of the poses of the
real gait cycles shipped in :mod:`gaitrs.gait_cycles`, computed by
``tools/cluster_key_poses.py`` and shipped as ``gaitrs/data/key_poses.json``, whose header names
the sources, the method, the seed and the command that regenerates it.

Angles follow the contract (method.md §7): degrees, sagittal, lab frame, columns in
:data:`JOINT_NAMES` order. Phase has period 1, phase 0 being right foot initial contact. Each key
pose covers one contiguous interval of the cycle and together they tile it; the set is closed
under mirroring (left and right exchanged), the mirror of a key pose being the key pose half a
cycle away.

>>> from gaitrs import key_poses
>>> poses = key_poses.load()
>>> len(poses), key_poses.as_array().shape
(6, (6, 10))
>>> [p.name for p in poses]
['key0', 'key1', 'key2', 'key3', 'key4', 'key5']
"""

from __future__ import annotations

import copy
import json
from dataclasses import dataclass
from functools import cache
from importlib import resources

import numpy as np

__all__ = ["JOINT_NAMES", "KeyPose", "as_array", "header", "load"]

JOINT_NAMES: tuple[str, ...] = (
    "hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r",
    "shoulder_l", "elbow_l", "shoulder_r", "elbow_r",
)
"""The ten joint angles in contract order (the columns of :func:`as_array`)."""

_PHASE_EPS = 1e-9  # so that interval ends given to three decimals meet without gap or overlap


@dataclass(frozen=True)
class KeyPose:
    """One key pose: a cluster centre of real walking poses and the part of the cycle it covers.

    Attributes:
        name: ``"key0"`` … ``"key5"``, numbered by phase.
        angles: the ten contract angles (deg) by joint name, in :data:`JOINT_NAMES` order.
        phase: the mean phase of the cluster's poses, in [0, 1).
        phase_range: ``(start, end)``, the half-open phase interval the key pose covers;
            ``start`` is in [0, 1) and ``end`` in (start, start + 1], so ``end > 1`` means the
            interval wraps through phase 0.
        spread: per joint, the RMS deviation (deg) of the cluster's poses from this pose.
        size: number of training poses in the cluster.
        mirror: name of the key pose nearest to this one with left and right exchanged.
    """

    name: str
    angles: dict[str, float]
    phase: float
    phase_range: tuple[float, float]
    spread: dict[str, float]
    size: int
    mirror: str

    def as_array(self) -> np.ndarray:
        """The ten angles (deg) as a ``(10,)`` array in :data:`JOINT_NAMES` order."""
        return np.array([self.angles[j] for j in JOINT_NAMES])

    def covers(self, phase: float | np.ndarray) -> np.ndarray | bool:
        """Whether ``phase`` (any real, taken modulo 1) lies in :attr:`phase_range`."""
        start, end = self.phase_range
        offset = (np.asarray(phase, dtype=float) - start) % 1.0
        offset = np.where(offset > 1.0 - _PHASE_EPS, 0.0, offset)  # just below start is start
        inside = offset < end - start - _PHASE_EPS
        return bool(inside) if inside.ndim == 0 else inside


def header() -> dict:
    """The shipped JSON without its key poses: sources, method, seed, command, coverage.

    A fresh copy on each call."""
    return {key: copy.deepcopy(value) for key, value in _document().items() if key != "key_poses"}


@cache
def _document() -> dict:
    """The shipped ``key_poses.json``, parsed."""
    text = resources.files("gaitrs.data").joinpath("key_poses.json").read_text("utf-8")
    return json.loads(text)


def _key_pose(entry: dict) -> KeyPose:
    """A :class:`KeyPose` from one ``key_poses`` entry of the JSON."""
    return KeyPose(
        name=entry["name"],
        angles={j: float(entry["angles"][j]) for j in JOINT_NAMES},
        phase=float(entry["phase"]),
        phase_range=(float(entry["phase_range"][0]), float(entry["phase_range"][1])),
        spread={j: float(entry["spread_rms_deg"][j]) for j in JOINT_NAMES},
        size=int(entry["size"]),
        mirror=entry["mirror"],
    )


def load() -> tuple[KeyPose, ...]:
    """The six key poses, ordered by phase (``key0`` first); fresh objects on each call."""
    return tuple(sorted((_key_pose(e) for e in _document()["key_poses"]), key=lambda p: p.phase))


def as_array() -> np.ndarray:
    """The key poses' angles (deg) as a ``(6, 10)`` array: rows by phase, columns in
    :data:`JOINT_NAMES` order."""
    return np.array([pose.as_array() for pose in load()])
