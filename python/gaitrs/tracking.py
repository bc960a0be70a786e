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
from gaitrs._native import STATURE_RANGE, BodyModel, Camera, Observation, Pose, TrackConfig, _Tracker, fit_width
from gaitrs.errors import InvalidInputError

__all__ = ["STATURE_FRAMES", "FrameInput", "TrackedFrame", "Tracker", "fit_build", "silhouette_height"]

STATURE_FRAMES = 25
"""How many first frames :meth:`Tracker.track` reads to estimate the stature and build: about
one gait cycle at 25 frames/s, over which a walker's silhouette height varies by about ±2 %."""


BUILD_ROUNDS = 2
"""Rounds of :func:`fit_build`: track the first frames with the model so far, fit the width to
the poses found. Measured on six synthetic walkers (widths 0.8–1.3, statures 100–240 px, 25
frames): within 0.046 of the true width after one round, within 0.021 after two."""


def silhouette_height(mask: np.ndarray | Observation) -> int | None:
    """Rows from the silhouette's top to its bottom, ``None`` when it is empty or touches the
    image's top or bottom edge (a person partly out of view). ``mask`` is 2-D, or the
    :class:`gaitrs.Observation` of a frame."""
    if isinstance(mask, Observation):
        rows = mask.foreground_rows
        return None if rows is None or rows[0] == 0 or rows[1] == mask.height - 1 else rows[1] - rows[0] + 1
    mask = np.asarray(mask)
    if mask.ndim != 2:
        raise InvalidInputError(f"a mask is 2-D (height, width); got shape {mask.shape}")
    rows = np.flatnonzero(mask.any(axis=1))
    if rows.size == 0 or rows[0] == 0 or rows[-1] == mask.shape[0] - 1:
        return None
    return int(rows[-1] - rows[0] + 1)


FrameInput = tuple[np.ndarray, np.ndarray] | Observation
"""A frame as the tracker takes it: a (mask, edges) pair of uint8 ``H × W`` arrays, or the
:class:`gaitrs.Observation` made of them (with the tracker's PEF constants), which is not made
again: :func:`gaitrs.track_video` makes each in the thread that segments the frame."""


def _frame(item: object) -> FrameInput:
    """``item`` as an observation or a (mask, edges) pair of uint8 ``H × W`` numpy arrays of one
    shape, or :class:`gaitrs.InvalidInputError` saying what it is instead."""
    if isinstance(item, Observation):
        return item
    pair = tuple(item) if isinstance(item, (tuple, list, np.ndarray)) else None
    if pair is None or len(pair) != 2:
        raise InvalidInputError(f"a frame is a (mask, edges) pair of uint8 H×W arrays; got {type(item).__name__}")
    for name, image in zip(("mask", "edges"), pair):
        if not isinstance(image, np.ndarray) or image.ndim != 2 or image.dtype != np.uint8:
            got = f"{image.dtype} {image.shape}" if isinstance(image, np.ndarray) else type(image).__name__
            raise InvalidInputError(f"{name} must be a 2-D uint8 numpy array (height, width); got {got}")
    if pair[0].shape != pair[1].shape:
        raise InvalidInputError(f"mask is {pair[0].shape} (height, width) but edges is {pair[1].shape}")
    return pair


def _mask(frame: FrameInput) -> np.ndarray | Observation:
    """What :func:`silhouette_height` measures of a frame."""
    return frame if isinstance(frame, Observation) else frame[0]


@dataclass(frozen=True)
class TrackedFrame:
    """One frame's result: its index, the pose (``None`` when no person is seen), how the frame
    went (``tracked``, ``initialized``, ``recovered``, ``uncertain`` — fitted, but the walker not
    seen whole or the fit gone wrong — or ``no person``) and the whole-body PEF ``S``."""

    index: int
    pose: Pose | None
    status: str
    score: float | None


class Tracker:
    """Tracks one walker through frames of (mask, edges), uint8 ``H × W`` arrays.

    Args:
        model: the walker's body model, which overrides any estimate; ``None`` estimates it
            from the silhouettes: :meth:`track` fits stature and build to the first
            :data:`STATURE_FRAMES` frames (:func:`fit_build`), :meth:`step` takes the first
            frame's silhouette height as the stature and the generic build.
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
        """Track one frame; the pose, or ``None`` when no person is seen (or, with no model
        given, while the silhouette is under ``STATURE_RANGE[0]`` = 8 rows, too short for a
        body model).

        Any layout is taken (non-contiguous, negative strides). Raises
        :class:`gaitrs.InvalidInputError` when ``mask`` or ``edges`` is not a 2-D uint8 numpy
        array, when they differ in shape, or when the frame's size is not the camera's (the
        first frame's, without a camera given); :class:`gaitrs.InternalError` for a bug, after
        which the tracker starts afresh on the next frame. A pose holds only finite numbers.
        """
        return self._native.step(mask, edges)

    def _step(self, frame: FrameInput) -> Pose | None:
        """:meth:`step` of a frame (:data:`FrameInput`)."""
        return self._native.step_observation(frame) if isinstance(frame, Observation) else self._native.step(*frame)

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

    def track(self, frames: Iterable[FrameInput]) -> Iterator[TrackedFrame]:
        """Track every (mask, edges) of ``frames`` (or its :class:`gaitrs.Observation`, see
        :data:`FrameInput`), yielding a :class:`TrackedFrame` each.

        Without a model given, the first :data:`STATURE_FRAMES` frames are read ahead: the
        stature is their median silhouette height, the build (width factor) the one whose
        projections at the poses tracked there overlap the silhouettes best
        (:func:`fit_build`); then every frame is tracked with that model from the first.

        Raises :class:`gaitrs.InvalidInputError` at an item that is not a (mask, edges) pair of
        uint8 ``H × W`` arrays (or an observation with the tracker's PEF constants) of the
        first frame's size.
        """
        frames = map(_frame, frames)
        first: list[FrameInput] = []
        if self._native.model is None:
            first = list(itertools.islice(frames, STATURE_FRAMES))
            model = fit_build(first, self._camera, self._config)
            if model is not None:
                self._native = _Tracker(self._key_poses, model, self._camera, self._config)
        for index, frame in enumerate(itertools.chain(first, frames)):
            pose = self._step(frame)
            yield TrackedFrame(index, pose, self.status, self.score)


def fit_build(frames: list[FrameInput], camera: Camera | None = None, config: TrackConfig | None = None) -> BodyModel | None:
    """The walker's body model from a few frames of (mask, edges): the stature is the median
    silhouette height over the frames that show the whole person; the width factor is fitted
    (:func:`gaitrs.fit_width`) to the poses a tracker with the generic build finds in them.
    ``None`` when no frame shows the whole person at least ``STATURE_RANGE[0]`` pixels tall.
    Raises :class:`gaitrs.InvalidInputError` for a frame that is not a (mask, edges) pair of
    uint8 ``H × W`` arrays or an observation (:data:`FrameInput`)."""
    frames = [_frame(frame) for frame in frames]
    heights = [h for frame in frames if (h := silhouette_height(_mask(frame))) is not None and h >= STATURE_RANGE[0]]
    if not heights:
        return None
    model = BodyModel(float(np.median(heights)))
    for _ in range(BUILD_ROUNDS):
        model = _refit_width(model, frames, camera, config)
    return model


def _refit_width(model: BodyModel, frames: list[FrameInput], camera: Camera | None, config: TrackConfig | None) -> BodyModel:
    """``model`` with the width fitted to the poses a tracker with ``model`` finds in ``frames``."""
    tracker = _Tracker(np.asarray(key_poses.as_array(), dtype=float).tolist(), model, camera, config)
    observations, poses, directions = [], [], []
    pef = config.pef if config is not None else None
    for frame in frames:  # each observation made once, for the tracker and the fit
        observation = frame if isinstance(frame, Observation) else Observation(*frame, pef)
        pose = tracker.step_observation(observation)
        if pose is not None and silhouette_height(observation) is not None:
            observations.append(observation)
            poses.append(pose)
            directions.append(tracker.direction)
    width = fit_width(observations, poses, directions, model.stature, camera)
    return BodyModel(model.stature, width if width is not None else model.width)
