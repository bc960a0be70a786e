"""The tracker: ``from gaitrs import Tracker``.

A :class:`Tracker` follows one walker through frames of (mask, edges): it initializes from the
six key poses (:mod:`gaitrs.key_poses`) in both facings, then tracks frame to frame by the
hierarchical search of Ning et al. (2004): the global position, then each joint by Algorithm 1,
initializing again when the fit fails. The per-frame work is Rust, run with the GIL released.
A tracker pickles, so a long job can be split. Its measured accuracy is in the README.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from gaitrs import key_poses
from gaitrs._native import BodyModel, Camera, Pose, _Tracker

__all__ = ["TrackedFrame", "Tracker"]


@dataclass(frozen=True)
class TrackedFrame:
    """One frame's result: its index, the pose (``None`` when no person is seen), how the frame
    went (``tracked``, ``initialized``, ``recovered`` or ``no person``) and the whole-body PEF
    ``S``."""

    index: int
    pose: Pose | None
    status: str
    score: float | None


class Tracker:
    """Tracks one walker through frames of (mask, edges), uint8 ``H × W`` arrays.

    Args:
        model: the walker's body model; ``None`` takes the stature from the first frame's
            silhouette height.
        camera: the camera; ``None`` makes a default one for the frames' size.
    """

    def __init__(self, model: BodyModel | None = None, camera: Camera | None = None) -> None:
        self._native = _Tracker(np.asarray(key_poses.as_array(), dtype=float).tolist(), model, camera)

    def step(self, mask: np.ndarray, edges: np.ndarray) -> Pose | None:
        """Track one frame; the pose, or ``None`` when no person is seen."""
        return self._native.step(mask, edges)

    @property
    def status(self) -> str:
        """How the last frame went."""
        return self._native.status

    @property
    def score(self) -> float | None:
        """The last frame's whole-body S."""
        return self._native.score

    @property
    def direction(self) -> int | None:
        """The walker's facing found from the image: +1 image right, -1 image left."""
        return self._native.direction

    @property
    def evaluations(self) -> int:
        """How many times the PEF has scored a part or the whole body so far."""
        return self._native.evaluations

    @property
    def model(self) -> BodyModel | None:
        """The body model in use."""
        return self._native.model

    def track(self, frames: Iterable[tuple[np.ndarray, np.ndarray]]) -> Iterator[TrackedFrame]:
        """Track every (mask, edges) of ``frames``, yielding a :class:`TrackedFrame` each."""
        for index, (mask, edges) in enumerate(frames):
            pose = self.step(mask, edges)
            yield TrackedFrame(index, pose, self.status, self.score)
