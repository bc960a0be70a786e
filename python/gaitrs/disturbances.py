"""Synthetic walks with a disturbance, and their truth: what loss and recovery are measured on.

Each :class:`Disturbance` renders one walker as :mod:`gaitrs.synth` does (a textured scene, the
body model's limbs in clothing colours, blur and sensor noise) with one thing going wrong:

``pillar``
    the walker passes behind a pillar standing in the scene, narrower than her stride;
``panel``
    a panel nearer the camera than the walker, as tall as the view, crosses it the other way
    at a cyclist's speed and hides her as it passes;
``blank``
    the camera delivers black frames;
``exit``
    the walker walks out of the view at the side, turns round unseen and walks back in;
``passer-by``
    a second person, farther from the camera (smaller, higher in the image), crosses behind
    her the other way;
``lighting``
    the light drops suddenly to :data:`DIMMED` of what it was, and stays so.

:func:`render` yields :class:`DisturbedFrame` frames: a :class:`gaitrs.synth.SyntheticFrame`
whose ``mask`` is the walker's whole true silhouette (as if nothing hid her) and whose
``status`` is ``visible``/``partial``/``outside`` as the truth's, whether the frame is
disturbed (the pillar or the panel overlapping her columns, the passer-by touching her, a black
frame, any of her out of view, the frame where the light changes) and how much of her is
hidden. :func:`write` writes the video and ``truth.csv`` as :func:`gaitrs.synth.write_sequence`
does. :func:`assess` compares a track (``pose.csv``'s rows) with the truth: how many frames
after the disturbance the walker is found again, the errors before, during and after it, the
statuses, and whether the frames she could not be seen in were marked (``uncertain``, ``no
person``, ``too small``, ``no view``). ``benchmarks/recovery.py`` and ``tests/test_recovery.py``
track them.

>>> from gaitrs import disturbances
>>> shots = list(disturbances.render(disturbances.Disturbance("blank", at=30, length=5, frames=40)))
>>> [shot.index for shot in shots if shot.disturbed], float(shots[32].image.max())
([30, 31, 32, 33, 34], 0.0)
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from gaitrs import synth
from gaitrs._atomic import atomic_path
from gaitrs._truth_files import frame_status, video_fourcc
from gaitrs._native import JOINT_NAMES, BodyModel, Pose, place_on_floor
from gaitrs._native import render as render_body
from gaitrs.errors import GaitrsError, InvalidInputError
from gaitrs.posecsv import PoseRow, write_pose_csv

__all__ = ["DIMMED", "KINDS", "SCENE", "TRACKING_STATUSES", "WALKER", "DisturbedFrame", "Disturbance", "Errors",
           "Recovery", "assess", "disturbed_range", "render", "write"]

KINDS = ("pillar", "panel", "blank", "exit", "passer-by", "lighting")
"""The disturbances, in the order the benchmark reports them."""

DIMMED = 0.6
"""The ``lighting`` disturbance: the scene's brightness after the change, as a fraction."""

SCENE = synth.Scene(480, 240, fps=25.0, seed=11)
"""The default scene: a 120 px walker is about four seconds in view."""

WALKER = synth.Walker(stature=120.0, gait="cgm23", direction=1)
"""The default walker."""

PANEL_WIDTH = 0.3
"""The pillar's and the panel's width as a fraction of the walker's stature: wider than her
trunk, narrower than her stride."""

PANEL_COLOUR = (70.0, 95.0, 60.0)
"""The pillar's and the panel's colour, BGR: a dull green, unlike the scene's and the walker's."""

PANEL_SPEED = 10.0
"""The panel's speed, pixels per frame: 250 px/s, a cyclist's 15 km/h for a walker of 120 px
and 1.7 m. A slower one would be in view for most of the frames, and the tracker follows the
largest moving thing it sees first."""

PASSER_BY_SCALE = 0.8
"""The passer-by's stature against the walker's: she walks a quarter farther from the camera,
so her feet are a fifth of the way nearer the horizon (the image's middle row), and half a gait
cycle out of step."""

PASSER_BY_TINT = np.array([1.35, 0.8, 0.6], np.float32)
"""The passer-by's clothes against the walker's, per BGR channel: bluer."""


@dataclass(frozen=True)
class Disturbance:
    """One walk and what disturbs it.

    Attributes:
        kind: one of :data:`KINDS`.
        at: the frame where it begins: the first black frame, the light's change; roughly the
            first frame where the walker's front reaches the pillar, the panel or the passer-by
            (in the image's middle), or the image's side (``exit``). The frames actually
            disturbed are those :func:`render` marks.
        length: ``blank``: how many black frames; ``exit``: about how many frames the walker
            is wholly out of view.
        frames: frames in the walk.
        walker, scene: as in :mod:`gaitrs.synth`; the walker's ``x0`` is not used.
    """

    kind: str
    at: int = 60
    length: int = 8
    frames: int = 130
    walker: synth.Walker = WALKER
    scene: synth.Scene = SCENE

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InvalidInputError(f"unknown disturbance {self.kind!r}; known: {', '.join(KINDS)}")
        if not (0 <= self.at < self.frames and self.length >= 0):
            raise InvalidInputError(f"a disturbance needs 0 <= at < frames and length >= 0; got {self}")


@dataclass(frozen=True)
class DisturbedFrame(synth.SyntheticFrame):
    """A :class:`gaitrs.synth.SyntheticFrame`, whether the disturbance touches it and how much
    of the walker's silhouette it hides (the pillar's or the panel's share of it; 1 for a
    black frame and for the walker wholly out of view)."""

    disturbed: bool
    hidden: float


def _angles(disturbance: Disturbance) -> np.ndarray:
    """The walker's joint angles in each frame, frames × 10."""
    walker, scene = disturbance.walker, disturbance.scene
    return walker.cycle().angles(walker.phase + np.arange(disturbance.frames) / scene.fps * walker.cycles_per_second())


def _placed(model: BodyModel, scene: synth.Scene, x: float, angles: np.ndarray) -> Pose:
    return place_on_floor(model, Pose(float(x), 0.0, *map(float, angles)), scene.camera(), scene.floor())


def _poses(disturbance: Disturbance, model: BodyModel) -> tuple[list[Pose], np.ndarray]:
    """The walker's true pose and direction in each frame: she is in the image's middle at
    frame ``at`` (``exit``: her front reaches the image's side then, and she turns round
    unseen, so as to be wholly out of view for about ``length`` frames)."""
    walker, scene, at = disturbance.walker, disturbance.scene, disturbance.at
    step, angles = walker.speed() / scene.fps, _angles(disturbance)
    frames = np.arange(disturbance.frames)
    if disturbance.kind != "exit":
        xs = (scene.width - 1) / 2 + walker.direction * step * (frames - at)
        return [_placed(model, scene, x, a) for x, a in zip(xs, angles)], np.full(frames.shape, walker.direction)
    side = scene.width - 1 if walker.direction > 0 else 0
    touch = side - walker.direction * walker.margin()
    out = touch + walker.direction * step * (frames - at)
    turn = next((i for i in range(at, disturbance.frames)
                 if not render_body(model, _placed(model, scene, out[i], angles[i]), scene.camera(),
                                    walker.direction)[0].any()), disturbance.frames) + disturbance.length / 2
    xs = np.where(frames < turn, out, touch + walker.direction * step * (2 * turn - at - frames))
    return [_placed(model, scene, x, a) for x, a in zip(xs, angles)], np.where(frames < turn, 1, -1) * walker.direction


class _Painter:
    """Draws bodies and panels over the scene's background, then what the camera adds."""

    def __init__(self, scene: synth.Scene) -> None:
        self.scene = scene
        self.rng = np.random.default_rng(scene.seed + 1)
        self.backdrop = synth.background(scene).astype(np.float32)
        self.cloth = 1.0 + 0.08 * synth._fractal_noise(self.rng, scene.height, scene.width)[..., None]
        self.camera = scene.camera()

    def body(self, image: np.ndarray, model: BodyModel, pose: Pose, direction: int, tint=1.0) -> np.ndarray:
        """Draws a body over ``image``; its mask."""
        mask, labels = render_body(model, pose, self.camera, direction)
        colours = synth.palette(direction) * tint
        image[labels > 0] = (colours[labels] * self.cloth)[labels > 0]
        return mask

    def finish(self, image: np.ndarray, light: float = 1.0) -> np.ndarray:
        """``image`` seen in ``light``, blurred, noisy, as uint8."""
        image = image * light
        if self.scene.blur > 0:
            image = cv2.GaussianBlur(image, (0, 0), self.scene.blur)
        if self.scene.noise > 0:
            image += self.rng.normal(0.0, self.scene.noise, image.shape).astype(np.float32)
        return np.clip(np.rint(image), 0, 255).astype(np.uint8)


def _front(disturbance: Disturbance) -> float:
    """Where the walker's front is at frame ``at``."""
    walker = disturbance.walker
    return (disturbance.scene.width - 1) / 2 + walker.direction * walker.margin()


def _panel(disturbance: Disturbance, index: int) -> tuple[int, int]:
    """The columns ``[first, last)`` the pillar or the panel covers at frame ``index``: its
    near side at the walker's front at frame ``at``, the panel coming the other way."""
    walker, width = disturbance.walker, PANEL_WIDTH * disturbance.walker.stature
    speed = PANEL_SPEED if disturbance.kind == "panel" else 0.0
    near = _front(disturbance) - walker.direction * speed * (index - disturbance.at)
    left = near if walker.direction > 0 else near - width
    first, last = (int(np.clip(round(x), 0, disturbance.scene.width)) for x in (left, left + width))
    return first, last


def _passer_by(disturbance: Disturbance, model: BodyModel) -> list[Pose]:
    """The passer-by's pose in each frame: her front meets the walker's at frame ``at``, she
    walks the other way at her own speed."""
    walker, scene = disturbance.walker, disturbance.scene
    her = dataclasses.replace(walker, stature=model.stature, direction=-walker.direction, phase=walker.phase + 0.5)
    meet = _front(disturbance) + walker.direction * (her.margin() - 2.0)
    angles = her.cycle().angles(her.phase + np.arange(disturbance.frames) / scene.fps * her.cycles_per_second())
    xs = meet + her.direction * her.speed() / scene.fps * (np.arange(disturbance.frames) - disturbance.at)
    floor = scene.floor() - (1 - PASSER_BY_SCALE) * (scene.floor() - (scene.height - 1) / 2)
    camera = scene.camera()
    return [place_on_floor(model, Pose(float(x), 0.0, *map(float, a)), camera, floor) for x, a in zip(xs, angles)]


def _disturbed(disturbance: Disturbance, index: int, mask: np.ndarray, panel: tuple[int, int],
               behind: np.ndarray | None) -> bool:
    """Whether the disturbance touches frame ``index`` (see :class:`DisturbedFrame`)."""
    kind = disturbance.kind
    if kind in ("pillar", "panel"):
        columns = np.flatnonzero(mask.any(axis=0))
        return bool(columns.size and panel[0] < panel[1] and panel[0] <= columns[-1] and panel[1] > columns[0])
    if kind == "passer-by":
        return bool(np.any(cv2.dilate(mask, np.ones((5, 5), np.uint8)) & behind))
    if kind == "blank":
        return disturbance.at <= index < disturbance.at + disturbance.length
    if kind == "exit":
        return frame_status(mask) != "visible"
    return index == disturbance.at


def render(disturbance: Disturbance) -> Iterator[DisturbedFrame]:
    """Render the disturbed walk, one :class:`DisturbedFrame` at a time."""
    walker, scene, kind = disturbance.walker, disturbance.scene, disturbance.kind
    model = BodyModel(walker.stature, walker.width)
    painter = _Painter(scene)
    poses, directions = _poses(disturbance, model)
    passer_by = BodyModel(PASSER_BY_SCALE * walker.stature, walker.width)
    others = _passer_by(disturbance, passer_by) if kind == "passer-by" else None
    for index, pose in enumerate(poses):
        image, behind, panel = painter.backdrop.copy(), None, (0, 0)
        if others is not None:
            behind = painter.body(image, passer_by, others[index], -walker.direction, PASSER_BY_TINT)
        mask = painter.body(image, model, pose, int(directions[index]))
        if kind in ("pillar", "panel"):
            panel = _panel(disturbance, index)
            image[: int(scene.floor()), panel[0] : panel[1]] = PANEL_COLOUR
        light = DIMMED if kind == "lighting" and index >= disturbance.at else 1.0
        pixels = painter.finish(image, light)
        disturbed = _disturbed(disturbance, index, mask, panel, behind)
        if kind == "blank" and disturbed:
            pixels[:] = 0
        status = frame_status(mask)
        if kind == "blank" and disturbed or status == "outside":
            hidden = 1.0
        else:
            hidden = float(np.count_nonzero(mask[:, panel[0] : panel[1]])) / max(1, np.count_nonzero(mask))
        yield DisturbedFrame(index, index / scene.fps, pixels, mask, pose, status, disturbed, hidden)


def disturbed_range(shots: list[DisturbedFrame]) -> tuple[int, int]:
    """The first disturbed frame and the one after the last, ``(start, end)``; for ``exit``
    the frames from her first leaving to her being wholly back."""
    marked = [shot.index for shot in shots if shot.disturbed]
    if not marked:
        raise InvalidInputError("the disturbance touches no frame: the walk is too short for it")
    return marked[0], marked[-1] + 1


def write(out_dir: str | os.PathLike[str], disturbance: Disturbance, video_name: str = "walk.mp4") -> list[DisturbedFrame]:
    """Render ``disturbance`` into ``out_dir``: the video, ``truth.csv`` (the true pose of every
    frame, status ``visible``/``partial``/``outside``) and ``disturbance.json`` (the settings and
    the disturbed frames); the frames rendered. Each file appears whole or not at all."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    scene = disturbance.scene
    shots = []
    with atomic_path(out / video_name) as temporary:
        writer = cv2.VideoWriter(str(temporary), video_fourcc(out / video_name), scene.fps, (scene.width, scene.height))
        if not writer.isOpened():
            raise GaitrsError(f"OpenCV cannot write {Path(video_name).suffix} video here")
        try:
            for shot in render(disturbance):
                writer.write(shot.image)
                shots.append(dataclasses.replace(shot, image=np.empty((0, 0, 3), np.uint8)))
        finally:
            writer.release()
    write_pose_csv(out / "truth.csv", (PoseRow(s.index, s.time_s, s.pose, None, s.status) for s in shots))
    start, end = disturbed_range(shots)
    description = dataclasses.asdict(disturbance) | {"disturbed": [start, end]}
    description["walker"]["gait"] = disturbance.walker.cycle().name
    with atomic_path(out / "disturbance.json") as temporary:
        temporary.write_text(json.dumps(description, indent=2) + "\n")
    return shots


TRACKING_STATUSES = frozenset({"tracked", "initialized", "recovered", "started"})
"""The statuses of a frame the tracker fitted as usual; any other marks a frame it could not see
(or not see whole)."""

BACK_FRAMES = 5
""":func:`assess`: the walker is found again once this many frames in a row are back (a pose of a
tracking status, the pelvis within :data:`BACK_PELVIS`)."""

BACK_PELVIS = 0.04
"""The pelvis of a frame that is back lies within this fraction of the stature of the truth
(4.8 px at 120 px; tracking leaves about 1 px)."""

BACK_LEGS = 10.0
""":func:`assess`: the legs are right again once, moreover, the median over :data:`BACK_FRAMES`
frames of the four leg angles' mean error is within this, degrees (the tracker swaps the legs
now and then, for a few frames, even undisturbed)."""

_LEGS = ("hip_l", "knee_l", "hip_r", "knee_r")


@dataclass(frozen=True)
class Errors:
    """Errors over a stretch of frames against the truth: the mean absolute error of the ten
    joint angles (degrees) and of the pelvis (pixels) over the frames with a pose, how many
    those are of how many frames, and how many frames got each status."""

    joints: float | None
    pelvis: float | None
    posed: int
    frames: int
    statuses: dict[str, int]


@dataclass(frozen=True)
class Recovery:
    """How the tracker went through a disturbance (:func:`assess`).

    Attributes:
        kind: the disturbance.
        start, end: the disturbed frames, ``[start, end)``.
        before, during, after: :class:`Errors` over ``[0, start)``, ``[start, end)`` and
            ``[end, frames)``.
        recovery: frames from ``end`` to the first of :data:`BACK_FRAMES` frames in a row that
            are back (:data:`BACK_PELVIS`), 0 when the first frame after the disturbance is;
            ``None`` when the walker is never found again.
        legs: the same, the legs also right (:data:`BACK_LEGS`).
        hidden: the frames at least half hidden (:attr:`DisturbedFrame.hidden`), and
        marked: how many of them got a status outside :data:`TRACKING_STATUSES`.
        false_marks: frames before the disturbance with such a status.
    """

    kind: str
    start: int
    end: int
    before: Errors
    during: Errors
    after: Errors
    recovery: int | None
    legs: int | None
    hidden: int
    marked: int
    false_marks: int


def _errors(pairs: list[tuple[DisturbedFrame, PoseRow]]) -> Errors:
    posed = [(shot.pose, row.pose) for shot, row in pairs if row.pose is not None]
    statuses = dict(sorted(Counter(row.status for _, row in pairs).items()))
    if not posed:
        return Errors(None, None, 0, len(pairs), statuses)
    joints = np.mean([[abs(getattr(found, j) - getattr(true, j)) for j in JOINT_NAMES] for true, found in posed])
    pelvis = np.mean([np.hypot(found.x - true.x, found.y - true.y) for true, found in posed])
    return Errors(float(joints), float(pelvis), len(posed), len(pairs), statuses)


def _back(shot: DisturbedFrame, row: PoseRow, stature: float) -> tuple[bool, float]:
    """Whether a frame's pose is where the walker is, and its legs' mean error."""
    if row.pose is None or row.status not in TRACKING_STATUSES:
        return False, math.inf
    pelvis = math.hypot(row.pose.x - shot.pose.x, row.pose.y - shot.pose.y)
    legs = float(np.mean([abs(getattr(row.pose, j) - getattr(shot.pose, j)) for j in _LEGS]))
    return pelvis <= BACK_PELVIS * stature, legs


def _found(back: list[tuple[bool, float]], end: int, legs: float) -> int | None:
    """Frames from ``end`` to the first :data:`BACK_FRAMES` in a row that are back with the
    median leg error within ``legs``."""
    return next((t - end for t in range(end, len(back) - BACK_FRAMES + 1)
                 if all(ok for ok, _ in back[t : t + BACK_FRAMES])
                 and np.median([error for _, error in back[t : t + BACK_FRAMES]]) <= legs), None)


def assess(disturbance: Disturbance, shots: list[DisturbedFrame], rows: list[PoseRow]) -> Recovery:
    """How the tracked ``rows`` (``pose.csv``'s, one per frame of ``shots`` in order) went
    through ``disturbance``, against the truth of ``shots``."""
    if [row.frame for row in rows] != [shot.index for shot in shots]:
        raise InvalidInputError("the tracked rows must be the rendered frames', one each, in order")
    start, end = disturbed_range(shots)
    pairs = list(zip(shots, rows))
    back = [_back(shot, row, disturbance.walker.stature) for shot, row in pairs]
    hidden = [row for shot, row in pairs if shot.hidden >= 0.5]
    return Recovery(disturbance.kind, start, end, _errors(pairs[:start]), _errors(pairs[start:end]),
                    _errors(pairs[end:]), _found(back, end, math.inf), _found(back, end, BACK_LEGS), len(hidden),
                    sum(row.status not in TRACKING_STATUSES for row in hidden),
                    sum(row.status not in TRACKING_STATUSES for _, row in pairs[:start]))
