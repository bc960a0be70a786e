"""Where the walker walks and what the camera does to the picture.

A :class:`Scene` is a wall (plain, brick or panelled, with fractal texture) above a floor, a
soft shadow under and behind the walker's feet (it darkens, never colours), a mild light
gradient over everything, optical blur, sensor noise and JPEG compression. :meth:`Scene.draw`
picks one per walk; in some the wall is within 10–30 grey levels of the trousers in one channel
(low contrast, as grey trousers against a grey wall).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import cv2
import numpy as np

from gaitrs._texture import fractal_noise
from gaitrs.errors import InvalidInputError
from gaitrs.foreign.kinematics import Skeleton

__all__ = ["PATTERNS", "SIZES", "Scene", "backdrop", "finish", "light_field", "shadow"]

SIZES: tuple[tuple[int, int], ...] = ((352, 240), (384, 288), (320, 240), (480, 360), (640, 480), (400, 300))
"""Image sizes (width, height) :meth:`Scene.draw` picks from."""

PATTERNS: tuple[str, ...] = ("plain", "bricks", "panels")
"""Wall patterns."""


@dataclass(frozen=True)
class Scene:
    """A backdrop and a camera's finish, colours BGR 0–255.

    Attributes:
        width, height: image size, pixels.
        floor_row: row where the floor meets the walking plane (the soles of the walker).
        wall_row: row of the wall's foot (above ``floor_row``: the wall is behind the walker).
        eye_row: the camera's eye height in the image (the centre of the depth scale).
        wall, floor: base colours; ``pattern`` one of :data:`PATTERNS`; ``brick`` the brick
            (or panel) height in pixels; ``texture`` the fractal texture's amplitude, levels.
        shadow: the shadow's darkening at its deepest (0 none, 0.5 halves the light);
            ``shadow_blur`` its softness, pixels; ``shadow_cast`` how far it stretches behind
            the walker along the floor, in statures.
        light: the light gradient's amplitude (0.1 = ±10 % across the image), ``light_angle``
            its direction, degrees from image +x.
        blur: optical blur SD, pixels; ``noise`` sensor noise SD, levels; ``jpeg`` the JPEG
            quality every frame goes through (0 for none).
        seed: seed of the backdrop's texture and of the noise.
    """

    width: int
    height: int
    floor_row: float
    wall_row: float
    eye_row: float
    wall: tuple[float, float, float]
    floor: tuple[float, float, float]
    pattern: str
    brick: float
    texture: float
    shadow: float
    shadow_blur: float
    shadow_cast: float
    light: float
    light_angle: float
    blur: float
    noise: float
    jpeg: int
    seed: int

    def __post_init__(self) -> None:
        """Refuse a scene that cannot be drawn."""
        if not (16 <= self.width <= 4096 and 16 <= self.height <= 4096):
            raise InvalidInputError(f"image size must be 16 to 4096 px a side, got {self.width}x{self.height}")
        if not (0 < self.wall_row <= self.floor_row < self.height):
            raise InvalidInputError(f"need 0 < wall_row <= floor_row < height, got {self.wall_row}, {self.floor_row}, {self.height}")
        if self.pattern not in PATTERNS:
            raise InvalidInputError(f"pattern must be one of {PATTERNS}, got {self.pattern!r}")
        if not (self.blur >= 0 and self.noise >= 0 and 0 <= self.shadow < 1 and 0 <= self.jpeg <= 100):
            raise InvalidInputError("blur and noise must be >= 0, shadow in [0, 1), jpeg in [0, 100]")

    @classmethod
    def draw(
        cls, rng: np.random.Generator, size: tuple[int, int], stature: float, near: tuple[float, float, float] | None = None
    ) -> Scene:
        """A random scene of ``size`` for a walker ``stature`` px tall; given ``near`` (a
        colour the walker wears), the wall is made close to it (10–30 levels in one channel)."""
        width, height = size
        floor_row = float(rng.uniform(0.90, 0.965) * (height - 1))
        wall = _muted(rng, 60, 215) if near is None else _close_to(rng, near)
        floor = _muted(rng, 40, 150)
        return cls(
            width=width, height=height, floor_row=floor_row, wall_row=floor_row - float(rng.uniform(0.03, 0.12)) * stature,
            eye_row=floor_row - float(rng.uniform(0.4, 0.65)) * stature, wall=wall, floor=floor,
            pattern=str(rng.choice(PATTERNS)), brick=float(rng.uniform(0.035, 0.06)) * stature,
            texture=float(rng.uniform(4, 22)), shadow=float(rng.uniform(0.15, 0.5)), shadow_blur=float(rng.uniform(2, 7)),
            shadow_cast=float(rng.uniform(0.05, 0.5)), light=float(rng.uniform(0.0, 0.12)), light_angle=float(rng.uniform(0, 360)),
            blur=float(rng.uniform(0.3, 1.1)), noise=float(rng.uniform(1.0, 5.0)), jpeg=int(rng.choice([0, 60, 75, 90])),
            seed=int(rng.integers(2**31)),
        )

    @classmethod
    def from_dict(cls, values: dict) -> Scene:
        """The scene :meth:`to_dict` described."""
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in values.items()})

    def to_dict(self) -> dict:
        """Every field by name (JSON-ready)."""
        return dataclasses.asdict(self)


def _muted(rng: np.random.Generator, low: float, high: float) -> tuple[float, float, float]:
    """A grey between ``low`` and ``high`` tinted by up to 25 levels per channel (paint, not
    poster colours)."""
    grey = rng.uniform(low, high)
    return tuple(float(c) for c in np.clip(grey + rng.uniform(-25, 25, 3), 0, 255))


def _close_to(rng: np.random.Generator, colour: tuple[float, float, float]) -> tuple[float, float, float]:
    """A colour 10–30 levels from ``colour`` in one channel, within 6 in the others."""
    close = np.asarray(colour, float) + rng.uniform(-6, 6, 3)
    channel = int(rng.integers(3))
    step = rng.uniform(10, 30)
    close[channel] = colour[channel] + (step if colour[channel] + step <= 255 else -step)
    return tuple(float(c) for c in np.clip(close, 0, 255))


def _fractal(rng: np.random.Generator, height: int, width: int) -> np.ndarray:
    """Smooth random texture about [-1, 1]: noise at four scales, the coarse ones strongest."""
    return fractal_noise(rng, height, width, ((64, 0.45), (16, 0.3), (4, 0.15), (1, 0.1)))


def _pattern(scene: Scene, rng: np.random.Generator) -> np.ndarray:
    """The wall's pattern as a brightness offset (H×W levels): mortar and per-brick shades, or
    panel seams, or nothing."""
    rows, cols = np.mgrid[0 : scene.height, 0 : scene.width].astype(np.float32)
    if scene.pattern == "plain":
        return np.zeros_like(rows)
    if scene.pattern == "panels":
        panel = 5.0 * scene.brick
        seam = (np.abs((cols % panel) - panel / 2) > panel / 2 - 1.0).astype(np.float32)
        return -18.0 * seam + 6.0 * np.sign(np.sin(np.pi * cols / panel))
    course = np.floor(rows / scene.brick)
    length = 3.0 * scene.brick
    along = cols + (course % 2) * length / 2
    mortar = ((rows % scene.brick) < 1.2) | ((along % length) < 1.2)
    shades = rng.normal(0.0, 7.0, 4096).astype(np.float32)
    brick_id = (course * 131 + np.floor(along / length)).astype(np.int64) % 4096
    return np.where(mortar, 22.0, shades[brick_id])


def backdrop(scene: Scene) -> np.ndarray:
    """The empty scene: the patterned wall above the floor, both textured, float32 H×W×3."""
    rng = np.random.default_rng(scene.seed)
    rows = np.arange(scene.height, dtype=np.float32)[:, None, None]
    base = np.where(rows < scene.wall_row, np.float32(scene.wall), np.float32(scene.floor))
    wall_offset = np.where(rows[..., 0] < scene.wall_row, _pattern(scene, rng), 0.0)
    texture = scene.texture * _fractal(rng, scene.height, scene.width)
    skirting = np.abs(rows[..., 0] - scene.wall_row) < 0.012 * scene.height
    image = base + (wall_offset + texture)[..., None]
    image[np.broadcast_to(skirting, image.shape[:2])] *= 0.8
    return np.clip(image, 0, 255).astype(np.float32)


def shadow(scene: Scene, sk: Skeleton, stature: float) -> np.ndarray:
    """The light left on the floor (H×W float32, 1 = none taken): a soft dark patch under each
    foot and a fainter one stretching back from the walker along the floor."""
    patch = np.zeros((scene.height, scene.width), np.float32)
    for side in ("l", "r"):
        heel, toe = sk.joints[f"heel_{side}"], sk.joints[f"toe_{side}"]
        lift = max(0.0, scene.floor_row - max(heel[1], toe[1]))
        depth = float(np.exp(-lift / (0.05 * stature)))
        centre = ((heel + toe) / 2 + [0.0, 0.02 * stature]).astype(float)
        half = (max(abs(toe[0] - heel[0]) / 2 + 0.02 * stature, 2.0), 0.018 * stature)
        cv2.ellipse(patch, _int(centre), _int(half), 0.0, 0, 360, depth, -1)
    pelvis = sk.joints["pelvis"]
    back = -sk.facing * scene.shadow_cast * stature
    body = (float(pelvis[0] + back / 2), scene.floor_row - 0.01 * stature)
    cv2.ellipse(patch, _int(body), _int((0.18 * stature + abs(back) / 2, 0.02 * stature)), 0.0, 0, 360, 0.5, -1)
    soft = cv2.GaussianBlur(patch, (0, 0), max(scene.shadow_blur, 0.5))
    return 1.0 - scene.shadow * np.clip(soft, 0.0, 1.0)


def _int(point: tuple[float, float] | np.ndarray) -> tuple[int, int]:
    return int(round(float(point[0]))), int(round(float(point[1])))


def light_field(scene: Scene) -> np.ndarray:
    """The light gradient's factor at each pixel (H×W float32, about 1 ± ``scene.light``)."""
    rows, cols = np.mgrid[0 : scene.height, 0 : scene.width].astype(np.float32)
    angle = np.radians(scene.light_angle)
    reach = (cols / scene.width - 0.5) * np.cos(angle) + (rows / scene.height - 0.5) * np.sin(angle)
    return (1.0 + 2.0 * scene.light * reach).astype(np.float32)


def finish(image: np.ndarray, scene: Scene, light: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """What the camera makes of the light: the light gradient ``light`` (see
    :func:`light_field`), optical blur, sensor noise, JPEG compression; BGR uint8."""
    lit = image * light[..., None]
    if scene.blur > 0:
        lit = cv2.GaussianBlur(lit, (0, 0), scene.blur)
    if scene.noise > 0:
        lit += scene.noise * rng.standard_normal(lit.shape, dtype=np.float32)
    pixels = np.clip(np.rint(lit), 0, 255).astype(np.uint8)
    if scene.jpeg:
        ok, data = cv2.imencode(".jpg", pixels, [cv2.IMWRITE_JPEG_QUALITY, scene.jpeg])
        pixels = cv2.imdecode(data, cv2.IMREAD_COLOR) if ok else pixels
    return pixels
