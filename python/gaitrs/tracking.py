"""The tracker: ``from gaitrs import Tracker``.

A :class:`Tracker` follows one walker through frames of (mask, edges): it initializes from the
six key poses (:mod:`gaitrs.key_poses`) in both facings, then tracks frame to frame by the
hierarchical search of Ning et al. (2004): the global position, then each joint by Algorithm 1,
initializing again when the fit fails. The per-frame work is Rust, run with the GIL released.
A tracker pickles, so a long job can be split. Its measured accuracy is in docs/accuracy.md.
"""

from __future__ import annotations

import concurrent.futures
import itertools
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

import numpy as np

from gaitrs import horizon, identity, key_poses
from gaitrs._native import STATURE_RANGE, BodyModel, Camera, Observation, Pose, TrackConfig, _Tracker, fit_width
from gaitrs.errors import InvalidInputError

__all__ = [
    "BUILD_ROUNDS", "ENTRY_BACKWARD", "FrameInput", "LOOKAHEAD_FRAMES", "STATURE_FRAMES", "TrackedFrame", "Tracker", "fit_build",
    "silhouette_height",
]

STATURE_FRAMES = 25
"""How many frames showing the whole walker :meth:`Tracker.track` reads to estimate the stature
and build: about one gait cycle at 25 frames/s, over which a walker's silhouette height varies
by about ±2 %."""

LOOKAHEAD_FRAMES = 3 * STATURE_FRAMES
"""The most frames :meth:`Tracker.track` reads ahead for them: a walker entering the view is cut
by the image's side for a second or more (the first 45 frames of the real indoor video), and a
cut silhouette says little about the build (the model fits a cut walker poorly in any width)."""

ENTRY_BACKWARD = True
"""Whether :meth:`Tracker.track` tracks the frames before the first whole-walker frame backward,
from the last frame it read ahead. A walker entering cut by the image's side shows too little
to tell her facing, and an initialization there picks one by chance: on the real indoor video
all 48 entry frames were fitted facing right, the way she does not face. Tracked back from a
whole-walker stretch, where a recovery tries both facings, the facing found there carries into
the entry (cut by the side, a recovery keeps the facing), and all 48 face left. The first
whole frame, where the forward tracker is initialized, is reported as the backward tracker
found it."""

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
    seen whole or the fit gone wrong — or ``no person``), the whole-body PEF ``S`` and the
    facing the pose was fitted in (+1 image right, -1 left; ``None`` without a pose), and the
    image's evidence of its limbs' identity: how much S rises with the legs, and with the arms,
    exchanged side for side, and the pose's left and right feet on the image, each ``(first
    column, last column, the model sole's lowest row, the silhouette's sole row under it or
    None)`` (both ``None`` without a pose; see :mod:`gaitrs.identity`)."""

    index: int
    pose: Pose | None
    status: str
    score: float | None
    direction: int | None = None
    evidence: tuple[float, float] | None = None
    soles: identity.Soles | None = None


class Tracker:
    """Tracks one walker through frames of (mask, edges), uint8 ``H × W`` arrays.

    Args:
        model: the walker's body model, which overrides any estimate; ``None`` estimates it
            from the silhouettes: :meth:`track` fits stature and build to the first
            :data:`STATURE_FRAMES` frames (:func:`fit_build`), :meth:`step` takes the first
            frame's silhouette height as the stature and the generic build.
        camera: the camera; ``None`` makes one: :meth:`track` a level camera at the walker's
            hip height over the floor under her first whole silhouette
            (:func:`gaitrs.horizon.level_camera`), :meth:`step` the default one for the frames'
            size (the horizon at the image's centre).
        config: the tracker's constants (:class:`gaitrs.TrackConfig`); ``None`` for ours.
        stature: without a model, the walker's stature in pixels measured elsewhere, for
            :meth:`track` to fit only the build (``gaitrs track`` measures it on frames sampled
            over the whole video: one who does not walk quite parallel to the image changes
            size as she goes, by ±2 % in the real indoor video, and the first frames alone
            would size the model for where she enters).
    """

    def __init__(
        self, model: BodyModel | None = None, camera: Camera | None = None, config: TrackConfig | None = None,
        stature: float | None = None,
    ) -> None:
        self._key_poses = np.asarray(key_poses.as_array(), dtype=float).tolist()
        self._camera, self._config, self._stature = camera, config, stature
        self._native = _Tracker(self._key_poses, model, camera, config)

    @property
    def camera(self) -> Camera | None:
        """The camera in use: the one given, or the one :meth:`track` made (``None`` before it
        did, and for :meth:`step` without one given: the default of the frames' size)."""
        return self._camera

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
        return _step(self._native, frame)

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
    def evidence(self) -> tuple[float, float] | None:
        """The last frame's evidence of its limbs' identity: how much its whole-body S rises
        with the legs, and with the arms, exchanged side for side (:mod:`gaitrs.identity`)."""
        return self._native.evidence

    @property
    def evaluations(self) -> int:
        """How many times the PEF has scored a part or the whole body so far."""
        return self._native.evaluations

    @property
    def model(self) -> BodyModel | None:
        """The body model in use."""
        return self._native.model

    def track(self, frames: Iterable[FrameInput], threaded: bool = True, lag: int = identity.LAG,
              fps: float = 25.0) -> Iterator[TrackedFrame]:
        """Track every (mask, edges) of ``frames`` (or its :class:`gaitrs.Observation`, see
        :data:`FrameInput`), yielding a :class:`TrackedFrame` each, in order.

        Frames are read ahead until :data:`STATURE_FRAMES` show the whole walker (at most
        :data:`LOOKAHEAD_FRAMES`). Without a model given, the build (and the stature, unless
        given) is fitted to those from the first such frame on (:func:`fit_build`). The walker
        is initialized on that first whole frame and tracked forward from it; the frames up to
        it, where the walker enters cut by the image's side (or is too small), are tracked
        backward, from the last frame read ahead (:data:`ENTRY_BACKWARD`), in a thread beside
        the forward tracker unless ``threaded`` is false (the poses are the same).

        Each frame's legs are then taken the way round that follows the gait cycle over its
        run of frames (:mod:`gaitrs.identity`; ``fps``, the frames' rate, paces the cycle),
        decided ``lag`` frames behind the last frame tracked, and each run's as a whole the way
        round its footprints say (the near foot stands lower in the image), for which a run's
        first :data:`gaitrs.identity.FLOOR_SECONDS` are held: a frame is given back once both
        are decided, or at the run's end; ``lag=0`` gives each frame as fitted, at once.

        Raises :class:`gaitrs.InvalidInputError` at an item that is not a (mask, edges) pair of
        uint8 ``H × W`` arrays (or an observation with the tracker's PEF constants) of the
        first frame's size.
        """
        return identity.keep_apart(self._track(frames, threaded), active=lag > 0, lag=max(lag, 1), fps=fps)

    def _track(self, frames: Iterable[FrameInput], threaded: bool) -> Iterator[TrackedFrame]:
        """:meth:`track`, each frame as fitted."""
        frames = map(_frame, frames)
        given = self._native.model
        first_round = _FirstRound.of(self._stature, self._camera, self._config) if given is None else None
        first = _read_ahead(frames, STATURE_FRAMES, first_round)
        start = next((i for i, frame in enumerate(first) if _whole(frame)), 0)
        if self._camera is None:
            self._camera = (first_round.camera if first_round is not None and first_round.camera is not None
                            else _level_camera(first, start, given.stature if given is not None else self._stature))
            if self._camera is not None:
                self._native = _Tracker(self._key_poses, given, self._camera, self._config)
        if given is None:
            model = _fit_build(first[start : start + STATURE_FRAMES], self._camera, self._config, self._stature, first_round)
            if model is not None:
                self._native = _Tracker(self._key_poses, model, self._camera, self._config)
        if not ENTRY_BACKWARD:
            start = 0
        if start == 0:
            for index, frame in enumerate(itertools.chain(first, frames)):
                yield self._tracked(index, frame)
            return
        entry, ahead = self._entry_beside(first, start, threaded)
        yield from entry
        yield from ahead
        for index, frame in enumerate(frames, len(first)):
            yield self._tracked(index, frame)

    def _tracked(self, index: int, frame: FrameInput) -> TrackedFrame:
        """Frame ``index`` tracked forward."""
        pose = self._step(frame)
        if pose is None:
            return TrackedFrame(index, None, self.status, self.score)
        return TrackedFrame(index, pose, self.status, self.score, self.direction, self._native.evidence,
                            self._native.soles)

    def _entry_beside(self, frames: list[FrameInput], start: int,
                      threaded: bool) -> tuple[list[TrackedFrame], list[TrackedFrame]]:
        """The entry (:meth:`_entry`) and the frames read ahead from ``start`` on tracked
        forward (those after the entry's last), the entry in a thread of its own meanwhile if
        ``threaded``: each tracker runs in Rust with the GIL released, the two on two cores."""
        def ahead() -> list[TrackedFrame]:
            return [self._tracked(index, frame) for index, frame in enumerate(frames[start:], start)][1:]

        model = self._native.model  # read here: the forward tracker is busy once ahead() runs
        if not threaded:
            return self._entry(frames, start, model), ahead()
        with concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="gaitrs-entry") as pool:
            entry = pool.submit(self._entry, frames, start, model)
            forward = ahead()
            return entry.result(), forward

    def _entry(self, frames: list[FrameInput], start: int, model: BodyModel | None) -> list[TrackedFrame]:
        """``frames[: start + 1]`` tracked backward by a tracker of their own with ``model``
        (this one's), from the last of ``frames`` (the whole-walker frames after ``start`` let
        it settle, as a forward tracker does, before it reaches the entry). The forward
        tracker, initialized on frame ``start``, has not yet settled there."""
        back = _Tracker(self._key_poses, model, self._camera, self._config)  # the camera track() chose
        tracked = []
        for index in range(len(frames) - 1, -1, -1):
            pose = _step(back, frames[index])
            if index <= start:
                seen = pose is not None
                tracked.append(TrackedFrame(index, pose, back.status, back.score, back.direction if seen else None,
                                            back.evidence if seen else None, back.soles if seen else None))
        return tracked[::-1]


def _level_camera(frames: list[FrameInput], start: int, stature: float | None) -> Camera | None:
    """The level camera (:func:`gaitrs.horizon.level_camera`) over the floor under the whole
    walker of ``frames[start]``, for a walker of ``stature`` (``None``: :func:`_median_height`
    of the frames from ``start`` on, as :func:`fit_build` measures it); ``None`` where
    ``frames[start]`` does not show the whole walker."""
    if not frames or not _whole(frames[start]):
        return None
    stature = _median_height(frames[start : start + STATURE_FRAMES]) if stature is None else stature
    if stature is None:
        return None
    mask = _mask(frames[start])
    height, width = (mask.height, mask.width) if isinstance(mask, Observation) else np.asarray(mask).shape
    return horizon.level_camera(width, height, horizon.floor_row([mask]), stature)


def _median_height(frames: list[FrameInput]) -> float | None:
    """The median silhouette height (:func:`silhouette_height`) over ``frames``, of those at least
    ``STATURE_RANGE[0]`` rows tall; ``None`` without one."""
    heights = [h for frame in frames if (h := silhouette_height(_mask(frame))) is not None and h >= STATURE_RANGE[0]]
    return float(np.median(heights)) if heights else None


def _step(native: _Tracker, frame: FrameInput) -> Pose | None:
    """``native`` steps through one frame (:data:`FrameInput`)."""
    return native.step_observation(frame) if isinstance(frame, Observation) else native.step(*frame)


def _whole(frame: FrameInput) -> bool:
    """Whether the walker is seen whole in ``frame``: some foreground, touching none of the
    image's borders."""
    if isinstance(frame, Observation):
        rows = frame.foreground_rows
        return rows is not None and rows[0] > 0 and rows[1] < frame.height - 1 and not frame.touches_side
    mask = np.asarray(frame[0])
    if not mask.any():
        return False
    return not (mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any())


def _read_ahead(frames: Iterator[FrameInput], wanted: int, first_round: _FirstRound | None) -> list[FrameInput]:
    """Frames read until ``wanted`` of them show the whole walker, or :data:`LOOKAHEAD_FRAMES`
    have been read, each handed to ``first_round`` (if any) as it comes."""
    first, whole = [], 0
    for frame in itertools.islice(frames, LOOKAHEAD_FRAMES):
        first.append(frame)
        if first_round is not None:
            first_round.add(frame)
        whole += _whole(frame)
        if whole == wanted:
            break
    return first


def fit_build(
    frames: list[FrameInput], camera: Camera | None = None, config: TrackConfig | None = None,
    stature: float | None = None,
) -> BodyModel | None:
    """The walker's body model from a few consecutive frames of (mask, edges): the stature is
    ``stature`` if given, else the median silhouette height over the frames not cut by the
    image's top or bottom; the width factor is fitted (:func:`gaitrs.fit_width`) to the poses a
    tracker with the generic build finds in them, on the frames that show the whole walker (cut
    by no border; failing any, those with a height), :data:`BUILD_ROUNDS` times. ``None`` when
    no frame shows the whole person at least ``STATURE_RANGE[0]`` pixels tall. Raises
    :class:`gaitrs.InvalidInputError` for a frame that is not a (mask, edges) pair of uint8
    ``H × W`` arrays or an observation (:data:`FrameInput`)."""
    return _fit_build([_frame(frame) for frame in frames], camera, config, stature, None)


def _fit_build(
    frames: list[FrameInput], camera: Camera | None, config: TrackConfig | None, stature: float | None,
    first_round: _FirstRound | None,
) -> BodyModel | None:
    """:func:`fit_build` of checked frames, its first round taken from ``first_round`` when
    that tracked these very frames with this model."""
    measured = _median_height(frames)
    if measured is None:
        return None
    model = BodyModel(measured if stature is None else float(stature))
    done = first_round is not None and first_round.covers(frames, model, camera)
    pef = config.pef if config is not None else None
    # each observation made once, for every round's tracker and fit
    observations = ([observation for observation, _, _ in first_round.tracked] if done else
                    [frame if isinstance(frame, Observation) else Observation(*frame, pef) for frame in frames])
    wanted = _whole if any(_whole(o) for o in observations) else (lambda o: silhouette_height(o) is not None)
    for round_ in range(BUILD_ROUNDS):
        tracked = first_round.tracked if done and round_ == 0 else _track_round(model, observations, camera, config)
        model = _refit_width(model, tracked, wanted, camera)
    return model


_Tracked = list[tuple[Observation, Pose | None, int | None]]
"""Frames a tracker went through: each observation, the pose found there and the facing."""


def _track_round(model: BodyModel, observations: list[Observation], camera: Camera | None,
                 config: TrackConfig | None) -> _Tracked:
    """``observations`` tracked by a tracker of their own with ``model``."""
    tracker = _Tracker(np.asarray(key_poses.as_array(), dtype=float).tolist(), model, camera, config)
    return [(observation, tracker.step_observation(observation), tracker.direction) for observation in observations]


def _refit_width(model: BodyModel, tracked: _Tracked, wanted: Callable[[Observation], bool], camera: Camera | None) -> BodyModel:
    """``model`` with the width fitted to the poses ``tracked`` with it, on the frames that
    are ``wanted``."""
    kept = [(observation, pose, direction) for observation, pose, direction in tracked if pose is not None and wanted(observation)]
    fitted, poses, directions = ([frame[i] for frame in kept] for i in range(3))
    width = fit_width(fitted, poses, directions, model.stature, camera)
    return BodyModel(model.stature, width if width is not None else model.width)


class _FirstRound:
    """:func:`fit_build`'s first round tracked while :meth:`Tracker.track` reads the frames
    ahead (its thread would wait for them): from the first frame showing the whole walker,
    :data:`STATURE_FRAMES` frames, with the generic build of the stature given; the same
    tracker on the same frames as the round itself."""

    def __init__(self, model: BodyModel, camera: Camera | None, config: TrackConfig | None) -> None:
        self.model, self.camera, self.config = model, camera, config
        self.pef = config.pef if config is not None else None
        self.frames: list[FrameInput] = []
        self.tracked: _Tracked = []
        self._tracker: _Tracker | None = None

    @classmethod
    def of(cls, stature: float | None, camera: Camera | None, config: TrackConfig | None) -> _FirstRound | None:
        """The first round for a walker of ``stature``; ``None`` without one (the stature is
        then measured on the frames) or for one no body model takes (:func:`fit_build` says so,
        if it comes to a model)."""
        if stature is None:
            return None
        try:
            return cls(BodyModel(float(stature)), camera, config)
        except InvalidInputError:
            return None

    def add(self, frame: FrameInput) -> None:
        """Track the next frame read, if the round has started and is not yet done. Without a
        camera given, the round's first frame (the first showing the whole walker) sets the
        level camera (:func:`_level_camera`)."""
        if (self.frames or _whole(frame)) and len(self.frames) < STATURE_FRAMES:
            if self._tracker is None:
                if self.camera is None:
                    self.camera = _level_camera([frame], 0, self.model.stature)
                self._tracker = _Tracker(np.asarray(key_poses.as_array(), dtype=float).tolist(), self.model, self.camera,
                                         self.config)
            observation = frame if isinstance(frame, Observation) else Observation(*frame, self.pef)
            self.frames.append(frame)
            self.tracked.append((observation, self._tracker.step_observation(observation), self._tracker.direction))

    def covers(self, frames: list[FrameInput], model: BodyModel, camera: Camera | None) -> bool:
        """Whether this round tracked exactly ``frames`` with ``model`` and ``camera``."""
        return (model == self.model and camera == self.camera and len(frames) == len(self.frames)
                and all(a is b for a, b in zip(frames, self.frames)))
