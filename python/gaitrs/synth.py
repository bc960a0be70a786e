"""Synthetic walking sequences: the project's own body model driven by real walking motion.

A :class:`Walker` (stature, build, a real gait cycle from :mod:`gaitrs.gait_cycles`, cadence,
stride, facing) crosses a :class:`Scene` (image size, frame rate, a textured background, optical
blur and sensor noise). :func:`render_sequence` yields frames with their true poses and masks;
:func:`write_sequence` writes a video, the ground truth in the columns of ``pose.csv``
(method.md §7) and a ``sequence.json`` describing it all. :func:`pacing` is a walker who keeps
walking, back and forth across the view for as long as one likes (:func:`render_pacing`
renders it), for long runs.

>>> from gaitrs import synth
>>> frames = list(synth.render_sequence(synth.Walker(stature=120), synth.Scene(), frames=3))
>>> frames[0].image.shape, frames[0].status
((288, 384, 3), 'visible')
"""

from __future__ import annotations

import dataclasses
import os
import itertools
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from gaitrs import gait_cycles
from gaitrs._texture import fractal_noise
from gaitrs._truth_files import frame_status, video_fourcc, write_rendered
from gaitrs._native import PART_NAMES, BodyModel, Camera, Pose, place_on_floor, render
from gaitrs.errors import InvalidInputError

__all__ = [
    "DEFAULT_CADENCE",
    "DEFAULT_STRIDE_RATIO",
    "Scene",
    "SequenceFiles",
    "SyntheticFrame",
    "Walker",
    "pacing",
    "render_pacing",
    "render_sequence",
    "write_sequence",
]


def _mean_of_sources(attribute: str) -> float:
    values = [getattr(gait_cycles.load(name), attribute) for name in gait_cycles.available()]
    return float(np.mean([v for v in values if v is not None]))


DEFAULT_CADENCE: float = _mean_of_sources("cadence")
"""Steps per minute for a gait whose source gives none: the mean of the real walkers that do."""

DEFAULT_STRIDE_RATIO: float = _mean_of_sources("stride_ratio")
"""Stride length over stature for a gait whose source gives none: the real walkers' mean."""


@dataclass(frozen=True)
class Walker:
    """Who walks, and how.

    Attributes:
        stature: pixels, top of head to sole, at the walking plane.
        width: build factor of the body model (1 = generic).
        gait: a gait cycle name from :func:`gaitrs.gait_cycles.available`, or a
            :class:`gaitrs.gait_cycles.GaitCycle` of one's own (a walker with a gait of its own).
        direction: +1 faces and walks image right, -1 image left.
        cadence: steps per minute; ``None`` takes the gait source's, else :data:`DEFAULT_CADENCE`.
        stride_ratio: stride length over stature; ``None`` as for cadence.
        phase: gait phase at frame 0 (0 = right foot initial contact).
        x0: pelvis x at frame 0; ``None`` starts with the whole body just inside the image.
    """

    stature: float = 180.0
    width: float = 1.0
    gait: str | gait_cycles.GaitCycle = "cgm23"
    direction: int = 1
    cadence: float | None = None
    stride_ratio: float | None = None
    phase: float = 0.0
    x0: float | None = None

    def cycle(self) -> gait_cycles.GaitCycle:
        """The gait cycle walked."""
        return gait_cycles.load(self.gait) if isinstance(self.gait, str) else self.gait

    def cycles_per_second(self) -> float:
        """Gait cycles (strides) per second."""
        return (self.cadence or self.cycle().cadence or DEFAULT_CADENCE) / 120.0

    def speed(self) -> float:
        """Walking speed in pixels per second at the walking plane."""
        ratio = self.stride_ratio or self.cycle().stride_ratio or DEFAULT_STRIDE_RATIO
        return ratio * self.stature * self.cycles_per_second()

    def margin(self) -> float:
        """How far the pelvis stays from an image side for the whole body to be inside."""
        return 0.32 * self.stature * self.width + 2.0


@dataclass(frozen=True)
class Scene:
    """Where the walker walks and what the camera does to the picture.

    Attributes:
        width, height: image size in pixels.
        fps: frames per second.
        floor_row: image row where the floor crosses the walking plane; ``None`` = 94 % down.
        noise: standard deviation of the sensor noise, grey levels, per pixel and channel.
        blur: standard deviation of the optical blur, pixels (0 for none).
        seed: seed of the background texture, clothing texture and noise.
    """

    width: int = 384
    height: int = 288
    fps: float = 25.0
    floor_row: float | None = None
    noise: float = 3.0
    blur: float = 0.7
    seed: int = 0

    def camera(self) -> Camera:
        """The scene's camera: a normal lens centred on the image."""
        return Camera(self.width, self.height)

    def floor(self) -> float:
        """The floor row actually used."""
        return self.floor_row if self.floor_row is not None else 0.94 * (self.height - 1)


@dataclass(frozen=True)
class SyntheticFrame:
    """One rendered frame: BGR image (uint8 H×W×3), true mask (uint8 H×W, 255 on the body),
    true pose and whether the body is ``visible`` (wholly inside), ``partial`` or ``outside``."""

    index: int
    time_s: float
    image: np.ndarray
    mask: np.ndarray
    pose: Pose
    status: str


@dataclass(frozen=True)
class SequenceFiles:
    """What :func:`write_sequence` wrote."""

    video: Path
    truth: Path
    description: Path
    masks: Path | None
    frames: int


def _check(walker: Walker, scene: Scene, frames: int | None) -> None:
    BodyModel(walker.stature, walker.width)
    scene.camera()
    if walker.direction not in (1, -1):
        raise InvalidInputError(f"direction must be +1 or -1, got {walker.direction}")
    if isinstance(walker.gait, str) and walker.gait not in gait_cycles.available():
        raise InvalidInputError(f"unknown gait {walker.gait!r}; available: {', '.join(gait_cycles.available())}")
    if not (np.isfinite(scene.fps) and scene.fps > 0):
        raise InvalidInputError(f"fps must be positive, got {scene.fps}")
    if not (scene.noise >= 0 and scene.blur >= 0):
        raise InvalidInputError("noise and blur must be >= 0")
    if frames is not None and frames < 1:
        raise InvalidInputError(f"frames must be >= 1, got {frames}")


def crossing_frames(walker: Walker, scene: Scene) -> int:
    """How many frames the walker takes to cross the image with the whole body inside."""
    span = scene.width - 2.0 * walker.margin()
    if span <= 0:
        raise InvalidInputError(f"a walker {walker.stature:g} px tall does not fit across {scene.width} px")
    return max(1, int(span / (walker.speed() / scene.fps)) + 1)


def trajectory(walker: Walker, scene: Scene, frames: int) -> list[Pose]:
    """The walker's true pose in each frame: the gait cycle's angles at the frame's phase, the
    pelvis moving at the walker's speed, feet on the floor."""
    model, camera = BodyModel(walker.stature, walker.width), scene.camera()
    time = np.arange(frames) / scene.fps
    angles = walker.cycle().angles(walker.phase + time * walker.cycles_per_second())
    start = walker.x0
    if start is None:
        start = walker.margin() if walker.direction > 0 else scene.width - 1 - walker.margin()
    xs = start + walker.direction * walker.speed() * time
    poses = []
    for x, row in zip(xs, angles):
        pose = Pose(float(x), 0.0, *map(float, row))
        poses.append(place_on_floor(model, pose, camera, scene.floor()))
    return poses


def _fractal_noise(rng: np.random.Generator, height: int, width: int) -> np.ndarray:
    """Smooth random texture in about [-1, 1]: noise at four scales, coarse ones strongest."""
    return fractal_noise(rng, height, width, ((48, 0.5), (12, 0.3), (3, 0.15), (1, 0.05)))


def background(scene: Scene) -> np.ndarray:
    """A textured wall above a darker textured floor, BGR uint8 H×W×3."""
    rng = np.random.default_rng(scene.seed)
    wall, floor = np.array([150.0, 160.0, 170.0]), np.array([85.0, 95.0, 105.0])
    rows = np.arange(scene.height)[:, None, None]
    base = np.where(rows < scene.floor() - 0.02 * scene.height, wall, floor)
    texture = _fractal_noise(rng, scene.height, scene.width)[..., None] * 28.0
    return np.clip(base + texture, 0, 255).astype(np.uint8)


_CLOTHES = {"shirt": (60, 80, 170), "trousers": (120, 70, 45), "skin": (110, 140, 190), "shoes": (35, 35, 40)}
_MATERIAL = {
    "lower_torso": "trousers",
    "upper_torso": "shirt",
    "neck": "skin",
    "head": "skin",
    "thigh": "trousers",
    "shank": "trousers",
    "foot": "shoes",
    "upper_arm": "shirt",
    "forearm": "skin",
}
_FAR_SIDE_SHADE = 0.72


def palette(direction: int) -> np.ndarray:
    """Colour of each label (row 0 background), BGR: shirt, trousers, skin and shoes, the far
    side's limbs in shade."""
    far = "_l" if direction > 0 else "_r"
    colours = np.zeros((len(PART_NAMES) + 1, 3), np.float32)
    for index, name in enumerate(PART_NAMES, start=1):
        stem = name.removesuffix("_l").removesuffix("_r")
        shade = _FAR_SIDE_SHADE if name.endswith(far) else 1.0
        colours[index] = np.array(_CLOTHES[_MATERIAL[stem]]) * shade
    return colours


def pacing(walker: Walker, scene: Scene) -> Iterator[tuple[Pose, int]]:
    """The true pose and facing (+1 image right) in each frame, without end, of a walker who
    keeps walking: across the view with the whole body inside, as :func:`trajectory` starts,
    turning round on the spot at each side and walking back; the gait's phase runs on through
    the turns."""
    _check(walker, scene, None)
    crossing_frames(walker, scene)  # refuses a walker too large to cross
    model, camera, cycle = BodyModel(walker.stature, walker.width), scene.camera(), walker.cycle()
    span, step = scene.width - 1 - 2 * walker.margin(), walker.speed() / scene.fps
    for index in itertools.count():
        along = (step * index) % (2 * span)
        out = along < span
        x = walker.margin() + (along if out else 2 * span - along)
        if walker.direction < 0:
            x = scene.width - 1 - x
        angles = cycle.angles(walker.phase + index / scene.fps * walker.cycles_per_second())
        pose = place_on_floor(model, Pose(float(x), 0.0, *map(float, np.ravel(angles))), camera, scene.floor())
        yield pose, walker.direction if out else -walker.direction


def _render(walker: Walker, scene: Scene, poses: Iterable[tuple[Pose, int]]) -> Iterator[SyntheticFrame]:
    """Each (pose, facing) of ``poses`` rendered as a :class:`SyntheticFrame`."""
    model, camera = BodyModel(walker.stature, walker.width), scene.camera()
    rng = np.random.default_rng(scene.seed + 1)
    backdrop = background(scene).astype(np.float32)
    cloth = 1.0 + 0.08 * _fractal_noise(rng, scene.height, scene.width)[..., None]
    colours = {direction: palette(direction) for direction in (1, -1)}
    for index, (pose, direction) in enumerate(poses):
        mask, labels = render(model, pose, camera, direction)
        image = np.where(labels[..., None] > 0, colours[direction][labels] * cloth, backdrop)
        if scene.blur > 0:
            image = cv2.GaussianBlur(image, (0, 0), scene.blur)
        image += rng.normal(0.0, scene.noise, image.shape).astype(np.float32) if scene.noise > 0 else 0.0
        pixels = np.clip(np.rint(image), 0, 255).astype(np.uint8)
        yield SyntheticFrame(index, index / scene.fps, pixels, mask, pose, frame_status(mask))


def render_sequence(walker: Walker, scene: Scene, frames: int | None = None) -> Iterator[SyntheticFrame]:
    """Render the walker crossing the scene, one :class:`SyntheticFrame` at a time.

    ``frames=None`` renders the crossing with the whole body inside the image.
    """
    _check(walker, scene, frames)
    count = frames if frames is not None else crossing_frames(walker, scene)
    return _render(walker, scene, ((pose, walker.direction) for pose in trajectory(walker, scene, count)))


def render_pacing(walker: Walker, scene: Scene, frames: int) -> Iterator[SyntheticFrame]:
    """Render ``frames`` frames of :func:`pacing`, one :class:`SyntheticFrame` at a time."""
    _check(walker, scene, frames)
    return _render(walker, scene, itertools.islice(pacing(walker, scene), frames))


def _describe(walker: Walker, scene: Scene, frames: int) -> dict:
    camera = scene.camera()
    cycle = walker.cycle()
    return {
        "generator": "gaitrs.synth",
        "frames": frames,
        "walker": dataclasses.asdict(walker) | {"gait": cycle.name},
        "scene": dataclasses.asdict(scene) | {"floor_row": scene.floor()},
        "camera": {"width": camera.width, "height": camera.height, "focal": camera.focal, "cx": camera.cx, "cy": camera.cy},
        "speed_px_per_s": walker.speed(),
        "cycles_per_s": walker.cycles_per_second(),
        "gait_source": cycle.source,
    }


def write_sequence(
    out_dir: str | os.PathLike[str],
    walker: Walker = Walker(),
    scene: Scene = Scene(),
    frames: int | None = None,
    video_name: str = "walk.mp4",
    masks: bool = False,
) -> SequenceFiles:
    """Render a sequence into ``out_dir``: the video, ``truth.csv`` (the true pose of every
    frame in the columns of ``pose.csv``, status ``visible``/``partial``/``outside``),
    ``sequence.json`` and, with ``masks=True``, the true silhouettes as ``masks/NNNNNN.png``.

    Each file appears whole or not at all.
    """
    _check(walker, scene, frames)
    out = Path(out_dir)
    video_fourcc(out / video_name)  # the ending refused before anything is rendered
    mask_dir = out / "masks" if masks else None
    video, truth, description, count = write_rendered(
        out, video_name, render_sequence(walker, scene, frames), scene.fps, (scene.width, scene.height), mask_dir,
        ("sequence.json", lambda count: _describe(walker, scene, count)))
    return SequenceFiles(video, truth, description, mask_dir, count)
