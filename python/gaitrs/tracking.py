"""The tracker: ``from gaitrs import Tracker``.

A :class:`Tracker` follows one walker through frames of (mask, edges): it initializes from the
six key poses (:mod:`gaitrs.key_poses`) in both facings, then tracks frame to frame by the
hierarchical search of Ning et al. (2004): the global position, then each joint by Algorithm 1,
initializing again when the fit fails. The per-frame work is Rust, run with the GIL released.
A tracker pickles, so a long job can be split. Its measured accuracy is in the README.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from gaitrs import key_poses
from gaitrs._native import BodyModel, Camera, Pose, TrackConfig, _Tracker

__all__ = ["STATURE_FRAMES", "TrackedFrame", "Tracker", "silhouette_height"]

STATURE_FRAMES = 25
"""How many first frames :meth:`Tracker.track` reads to estimate the stature: about one gait
cycle at 25 frames/s, over which a walker's silhouette height varies by about ±2 %."""


def silhouette_height(mask: np.ndarray) -> int | None:
    """Rows from the silhouette's top to its bottom, ``None`` when it is empty or touches the
    image's top or bottom edge (a person partly out of view)."""
    rows = np.flatnonzero(np.asarray(mask).any(axis=1))
    if rows.size == 0 or rows[0] == 0 or rows[-1] == mask.shape[0] - 1:
        return None
    return int(rows[-1] - rows[0] + 1)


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
        model: the walker's body model; ``None`` estimates the stature from the silhouettes:
            :meth:`track` takes the median height over the first :data:`STATURE_FRAMES` frames
            that show the whole person, :meth:`step` the first frame's.
        camera: the camera; ``None`` makes a default one for the frames' size.
        config: the tracker's constants (:class:`gaitrs.TrackConfig`); ``None`` for ours.
    """

    def __init__(
        self, model: BodyModel | None = None, camera: Camera | None = None, config: TrackConfig | None = None
    ) -> None:
        self._key_poses = np.asarray(key_poses.as_array(), dtype=float).tolist()
        self._camera, self._config = camera, config
        self._native = _Tracker(self._key_poses, model, camera, config)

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
        frames = iter(frames)
        first: list[tuple[np.ndarray, np.ndarray]] = []
        if self._native.model is None:
            first = list(itertools.islice(frames, STATURE_FRAMES))
            heights = [h for mask, _ in first if (h := silhouette_height(mask)) is not None]
            if heights:
                model = BodyModel(float(np.median(heights)))
                self._native = _Tracker(self._key_poses, model, self._camera, self._config)
        for index, (mask, edges) in enumerate(itertools.chain(first, frames)):
            pose = self.step(mask, edges)
            yield TrackedFrame(index, pose, self.status, self.score)
