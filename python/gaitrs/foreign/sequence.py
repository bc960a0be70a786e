"""Foreign-body walks: one walker crossing one scene, rendered and written with the truth.

A :class:`ForeignWalk` says everything a sequence is made of; whatever it leaves ``None`` (the
body, the outfit, the scene) is drawn from its seed, so a walk is reproduced from its fields
alone. :func:`render` yields :class:`ForeignFrame` s; :func:`write` writes the video, the truth
in the columns of ``pose.csv`` (method.md §7), the true masks and ``walk.json``.

Nothing here uses the tracker's body model, projection or renderer: the walker is drawn by
:mod:`gaitrs.foreign.figure` and :mod:`gaitrs.foreign.clothes`, placed by
:mod:`gaitrs.foreign.kinematics`.

>>> from gaitrs.foreign import sequence
>>> frame = next(sequence.render(sequence.ForeignWalk(seed=3, seconds=0.2)))
>>> frame.image.dtype, frame.mask.max(), frame.status
(dtype('uint8'), np.uint8(255), 'visible')
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gaitrs import Pose, gait_cycles
from gaitrs._truth_files import frame_status, video_fourcc, write_rendered
from gaitrs.synth import SyntheticFrame
from gaitrs.errors import InvalidInputError
from gaitrs.foreign import motion as motions
from gaitrs.foreign.anthropometry import SEXES, Body
from gaitrs.foreign.clothes import Outfit, dress
from gaitrs.foreign.kinematics import Skeleton, View, pose_track
from gaitrs.foreign.paint import cloth_tile, paint
from gaitrs.foreign.scene import SIZES, Scene, backdrop, finish, light_field, shadow

__all__ = ["CYCLE_PREFIX", "RENDERER", "ForeignFrame", "ForeignWalk", "WalkFiles", "render", "write"]

RENDERER = 2
"""The renderer's version, written into ``walk.json``: raised whenever the same walk would be
drawn differently, so that a cache of rendered walks knows its files stale (2: the trunk's
lean drawn forward when forward, backward before)."""

CYCLE_PREFIX = "cycle:"
"""A walk's ``motion`` starting with this names a :mod:`gaitrs.gait_cycles` cycle (walked by
:func:`gaitrs.foreign.motion.varied_cycle`); otherwise it names a recorded trial."""


@dataclass(frozen=True)
class ForeignWalk:
    """One sequence.

    Attributes:
        seed: seeds everything drawn (the body, outfit, scene, a cycle's variation, noise).
        motion: a trial of :func:`gaitrs.foreign.motion.available`, or ``"cycle:<name>"``.
        facing: +1 faces and walks image right, -1 image left.
        stature: pixels, at the walking plane.
        size: image (width, height).
        fps: frames per second.
        seconds: duration; a trial is cut to its own length.
        start_s: where in a trial the walk starts.
        entering: start with the body partly outside the image (else just inside).
        sex, build: who is drawn (see :meth:`Body.draw`).
        depth: how much smaller the far limbs are than the near ones (0.01–0.04).
        low_contrast: make the wall close in colour to the trousers (or skirt).
        body, outfit, scene: given ones, or ``None`` to draw them from the seed.
    """

    seed: int
    motion: str = "cycle:cgm23"
    facing: int = 1
    stature: float = 180.0
    size: tuple[int, int] = (384, 288)
    fps: float = 25.0
    seconds: float = 3.0
    start_s: float = 0.0
    entering: bool = False
    sex: str = "male"
    build: float = 0.0
    depth: float = 0.02
    low_contrast: bool = False
    body: Body | None = None
    outfit: Outfit | None = None
    scene: Scene | None = None

    def __post_init__(self) -> None:
        """Refuse a walk that cannot be drawn, saying why."""
        _check(self)

    @classmethod
    def random(cls, seed: int) -> ForeignWalk:
        """A varied walk: any size of :data:`SIZES`, stature 120–220 px (as the height allows),
        either facing, a real trial or a varied mean cycle, 2–4 s, so as to cross the view."""
        rng = np.random.default_rng([seed, 0])
        size = SIZES[int(rng.integers(len(SIZES)))]
        trials, cycles = motions.available(), gait_cycles.available()
        name = str(rng.choice(trials)) if rng.random() < 0.6 else CYCLE_PREFIX + str(rng.choice(cycles))
        walk = cls(
            seed=seed, motion=name, facing=int(rng.choice([-1, 1])), stature=float(rng.uniform(120, min(220, 0.85 * size[1]))),
            size=size, entering=bool(rng.random() < 0.25), sex=str(rng.choice(SEXES)), build=float(rng.uniform(-1, 1)),
            depth=float(rng.uniform(0.01, 0.04)), low_contrast=bool(rng.random() < 0.3), seconds=4.0,
        )
        seconds = float(np.clip(_crossing_s(walk), 2.0, 4.0))
        if not name.startswith(CYCLE_PREFIX):
            length = motions.load(name).seconds()
            seconds = min(seconds, length)
            return dataclasses.replace(walk, seconds=seconds, start_s=float(rng.uniform(0.0, length - seconds)))
        return dataclasses.replace(walk, seconds=seconds)

    @classmethod
    def from_dict(cls, values: dict) -> ForeignWalk:
        """The walk :meth:`to_dict` (or ``walk.json``'s ``walk``) described."""
        fields = dict(values)
        fields["size"] = tuple(fields["size"])
        for key, kind in (("body", Body), ("outfit", Outfit), ("scene", Scene)):
            if fields.get(key) is not None:
                fields[key] = kind.from_dict(fields[key])
        return cls(**fields)

    def to_dict(self) -> dict:
        """Every field by name (JSON-ready)."""
        return dataclasses.asdict(self)

    def resolved(self) -> ForeignWalk:
        """This walk with its body, outfit and scene drawn from the seed where not given."""
        body = self.body or Body.draw(np.random.default_rng([self.seed, 1]), self.stature, self.sex, self.build)
        outfit = self.outfit or Outfit.draw(np.random.default_rng([self.seed, 2]), self.sex)
        close = outfit.lower_colour if self.low_contrast else None
        scene = self.scene or Scene.draw(np.random.default_rng([self.seed, 3]), self.size, self.stature, close)
        return dataclasses.replace(self, body=body, outfit=outfit, scene=scene)

    def angles(self) -> motions.Motion:
        """The motion walked, at the walk's frame rate and length."""
        frames = max(1, int(round(self.seconds * self.fps)))
        if self.motion.startswith(CYCLE_PREFIX):
            rng = np.random.default_rng([self.seed, 4])
            return motions.varied_cycle(self.motion[len(CYCLE_PREFIX) :], frames / self.fps, self.fps, rng)
        whole = motions.load(self.motion).resampled(self.fps)
        first = int(round(self.start_s * self.fps))
        picked = slice(first, first + frames)
        return dataclasses.replace(whole, angles=whole.angles[picked], trunk=whole.trunk[picked])

    def view(self) -> View:
        """How the walking plane is seen (the resolved scene's floor and eye height)."""
        walk = self.resolved()
        distance = walk.body.hip_separation / self.depth
        return View(walk.scene.floor_row, ((self.size[0] - 1) / 2.0, walk.scene.eye_row), distance)


@dataclass(frozen=True)
class ForeignFrame(SyntheticFrame):
    """One rendered frame as :class:`gaitrs.synth.SyntheticFrame` (its mask 255 on the person
    with what they wear and carry) and the joint centres drawn."""

    skeleton: Skeleton


@dataclass(frozen=True)
class WalkFiles:
    """What :func:`write` wrote."""

    video: Path
    truth: Path
    description: Path
    masks: Path
    frames: int


def _check(walk: ForeignWalk) -> None:
    if walk.facing not in (1, -1):
        raise InvalidInputError(f"facing must be +1 or -1, got {walk.facing}")
    if not (np.isfinite(walk.fps) and 1.0 <= walk.fps <= 1000.0):
        raise InvalidInputError(f"fps must be 1 to 1000, got {walk.fps}")
    if not (np.isfinite(walk.seconds) and 0.0 < walk.seconds <= 60.0 and walk.start_s >= 0.0):
        raise InvalidInputError(f"seconds must be in (0, 60] and start_s >= 0, got {walk.seconds}, {walk.start_s}")
    if len(walk.size) != 2 or not all(16 <= int(v) <= 4096 for v in walk.size):
        raise InvalidInputError(f"size must be (width, height), 16 to 4096 px each, got {walk.size}")
    if not (np.isfinite(walk.stature) and 20.0 <= walk.stature <= 0.95 * walk.size[1]):
        raise InvalidInputError(f"stature must be 20 px to 95 % of the image height ({walk.size[1]}), got {walk.stature}")
    if not (0.0 <= walk.depth <= 0.2):
        raise InvalidInputError(f"depth must be within [0, 0.2], got {walk.depth}")
    if walk.sex not in SEXES:
        raise InvalidInputError(f"sex must be one of {SEXES}, got {walk.sex!r}")
    if walk.motion.startswith(CYCLE_PREFIX):
        if walk.motion[len(CYCLE_PREFIX) :] not in gait_cycles.available():
            raise InvalidInputError(f"unknown cycle {walk.motion!r}; available: {gait_cycles.available()}")
    elif walk.motion not in motions.available():
        raise InvalidInputError(f"unknown motion {walk.motion!r}; available: {motions.available()} or {CYCLE_PREFIX}<cycle>")


def _extent(walk: ForeignWalk, sk: Skeleton) -> tuple[float, float]:
    """The leftmost and rightmost image column the walker covers in one frame."""
    points = np.concatenate([layer.outline for layer in dress(walk.outfit, walk.body, sk)])
    return float(points[:, 0].min()), float(points[:, 0].max())


def _track(walk: ForeignWalk) -> list[Skeleton]:
    """The skeletons of every frame, the first placed just inside the entering side of the
    image (or partly outside it, for a walker ``entering``)."""
    walk = walk.resolved()
    move, view, width = walk.angles(), walk.view(), walk.size[0]
    start = (width - 1) / 2.0
    for _ in range(3):  # the depth scales make a shift not quite one to one: settle in three
        first = pose_track(walk.body, move.angles[:1], move.trunk[:1], walk.facing, view, start)[0]
        left, right = _extent(walk, first)
        inside = -0.6 * (right - left) if walk.entering else 2.0
        start += (inside - left) if walk.facing > 0 else (width - 1 - inside - right)
    return pose_track(walk.body, move.angles, move.trunk, walk.facing, view, start)


def _crossing_s(walk: ForeignWalk) -> float:
    """Seconds the walker takes to cross the view at the speed its legs give it."""
    track = _track(walk)
    travelled = abs(track[-1].joints["pelvis"][0] - track[0].joints["pelvis"][0])
    speed = travelled / max(len(track) - 1, 1) * walk.fps
    left, right = _extent(walk.resolved(), track[0])
    span = walk.size[0] - (right - left) * (0.4 if walk.entering else 1.0)
    return span / max(speed, 1e-6)


def render(walk: ForeignWalk) -> Iterator[ForeignFrame]:
    """Render the walk, one :class:`ForeignFrame` at a time."""
    walk = walk.resolved()
    move, scene = walk.angles(), walk.scene
    tile = cloth_tile(np.random.default_rng([walk.seed, 5]))
    noise = np.random.default_rng([scene.seed, 1])
    empty, light = backdrop(scene), light_field(scene)
    for index, sk in enumerate(_track(walk)):
        painted = paint(dress(walk.outfit, walk.body, sk), scene.width, scene.height, sk.joints["pelvis"], tile)
        ground = empty * shadow(scene, sk, walk.stature)[..., None]
        image = finish(ground * (1.0 - painted.alpha[..., None]) + painted.colour, scene, light, noise)
        x, y = sk.joints["pelvis"]
        pose = Pose(float(x), float(y), *map(float, move.angles[index]))
        yield ForeignFrame(index, index / walk.fps, image, painted.mask, pose, frame_status(painted.mask), sk)


def _describe(walk: ForeignWalk, frames: int) -> dict:
    move, view = walk.angles(), walk.view()
    return {
        "generator": "gaitrs.foreign",
        "renderer": RENDERER,
        "frames": frames,
        "walk": walk.to_dict(),
        "view": dataclasses.asdict(view),
        "motion": {"name": move.name, "source": move.source, "derivation": list(move.derivation)},
    }


def write(out_dir: str | os.PathLike[str], walk: ForeignWalk, video_name: str = "walk.avi") -> WalkFiles:
    """Render ``walk`` into ``out_dir``: the video (MJPG for ``.avi``/``.mkv``, mp4v for
    ``.mp4``), ``truth.csv`` (the true pose of every frame in the columns of ``pose.csv``),
    ``masks/NNNNNN.png`` and ``walk.json`` (the walk resolved: seed, body, outfit, scene, view
    and motion, enough to render it again). Each file appears whole or not at all."""
    walk = walk.resolved()
    out = Path(out_dir)
    video_fourcc(out / video_name)  # the ending refused before anything is rendered
    video, truth, description, count = write_rendered(
        out, video_name, render(walk), walk.fps, walk.size, out / "masks", ("walk.json", lambda count: _describe(walk, count)))
    return WalkFiles(video, truth, description, out / "masks", count)
