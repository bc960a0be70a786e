"""Painting a frame's layers: supersampled polygons, soft edges, cloth texture, the true mask.

The layers are filled at :data:`SUPERSAMPLE` × the image's resolution (only in the box around
the person), each later layer over the earlier ones, then averaged down (``INTER_AREA``): the
person's colour (premultiplied by its coverage) and its coverage, so edges are soft as a
lens makes them. The true mask is where the coverage is at least half: the union of every
region of the person, the clothes and the bag included, since all of them move with the walker
and are what a background subtraction sees.

Cloth texture is a seeded noise tile fixed to the walker (it moves with the pelvis), a
different patch of it per material.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from gaitrs.foreign.clothes import Layer

__all__ = ["SUPERSAMPLE", "Painted", "cloth_tile", "paint"]

SUPERSAMPLE = 3
"""Subpixels per pixel along each axis."""

_SHIFT = 3  # fractional bits of the polygon vertices given to cv2.fillPoly
_TILE = 256
_MATERIALS = ("skin", "hair", "shirt", "trousers", "legs", "skirt", "coat", "shoes", "bag", "fold")


@dataclass(frozen=True)
class Painted:
    """The person painted: ``colour`` (H×W×3 float32, premultiplied by coverage), ``alpha``
    (H×W float32 coverage 0–1) and ``mask`` (H×W uint8, 255 where coverage ≥ ½)."""

    colour: np.ndarray
    alpha: np.ndarray
    mask: np.ndarray


def cloth_tile(rng: np.random.Generator) -> np.ndarray:
    """A seamless-enough noise tile (``_TILE`` square, mean 0, SD about 1): fine weave plus
    larger blotches and soft horizontal creases."""
    def noise(rows: int, cols: int) -> np.ndarray:
        coarse = rng.standard_normal((rows, cols)).astype(np.float32)
        return cv2.resize(coarse, (_TILE, _TILE), interpolation=cv2.INTER_CUBIC)

    fine = cv2.GaussianBlur(noise(_TILE, _TILE), (0, 0), 1.0)
    tile = 0.6 * fine + 0.7 * noise(_TILE // 16, _TILE // 16) + 0.25 * noise(_TILE // 8, _TILE // 24)
    return tile / max(float(tile.std()), 1e-6)


def _box(layers: list[Layer], width: int, height: int) -> tuple[int, int, int, int] | None:
    """The image box (x0, y0, x1, y1) around every layer, two pixels wider, inside the image."""
    points = np.concatenate([layer.outline for layer in layers])
    x0, y0 = np.floor(points.min(axis=0)).astype(int) - 2
    x1, y1 = np.ceil(points.max(axis=0)).astype(int) + 3
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, width), min(y1, height)
    return (x0, y0, x1, y1) if x1 > x0 and y1 > y0 else None


def _fill(layers: list[Layer], box: tuple[int, int, int, int]) -> np.ndarray:
    """Subpixel labels: 0 outside the person, else 1 + the index of the topmost layer."""
    x0, y0, x1, y1 = box
    labels = np.zeros(((y1 - y0) * SUPERSAMPLE, (x1 - x0) * SUPERSAMPLE), np.uint8)
    origin = np.array([x0, y0], float)
    for index, layer in enumerate(layers, start=1):
        sub = (layer.outline - origin + 0.5) * SUPERSAMPLE - 0.5  # subpixel centres on pixel centres
        vertices = np.rint(sub * (1 << _SHIFT)).astype(np.int32)
        cv2.fillPoly(labels, [vertices], index, lineType=cv2.LINE_8, shift=_SHIFT)
    return labels


def paint(
    layers: list[Layer], width: int, height: int, anchor: np.ndarray, tile: np.ndarray | None = None
) -> Painted:
    """Paint ``layers`` (far to near) into an image ``width`` × ``height``; the texture
    ``tile`` (see :func:`cloth_tile`) is fixed to the image point ``anchor`` (the pelvis)."""
    colour = np.zeros((height, width, 3), np.float32)
    alpha = np.zeros((height, width), np.float32)
    box = _box(layers, width, height) if layers else None
    if box is None:
        return Painted(colour, alpha, alpha.astype(np.uint8))
    labels = _fill(layers, box)
    palette = np.array([(0.0, 0.0, 0.0)] + [layer.colour for layer in layers], np.float32)
    strength = np.array([0.0] + [layer.texture for layer in layers], np.float32)
    sub = palette[labels]
    if tile is not None and strength.any():
        sub *= 1.0 + (strength[labels] * _texture(tile, layers, labels, box, anchor))[..., None]
    x0, y0, x1, y1 = box
    size = (x1 - x0, y1 - y0)
    colour[y0:y1, x0:x1] = cv2.resize(sub, size, interpolation=cv2.INTER_AREA)
    alpha[y0:y1, x0:x1] = cv2.resize((labels > 0).astype(np.float32), size, interpolation=cv2.INTER_AREA)
    mask = np.where(alpha >= 0.5, 255, 0).astype(np.uint8)
    return Painted(colour, alpha, mask)


def _texture(
    tile: np.ndarray, layers: list[Layer], labels: np.ndarray, box: tuple[int, int, int, int], anchor: np.ndarray
) -> np.ndarray:
    """The texture value at each subpixel: the tile read relative to the anchor, each material
    from its own patch."""
    x0, y0 = box[0], box[1]
    rows = np.arange(labels.shape[0]) + (y0 - anchor[1]) * SUPERSAMPLE
    cols = np.arange(labels.shape[1]) + (x0 - anchor[0]) * SUPERSAMPLE
    material = np.array([0] + [_MATERIALS.index(layer.material) for layer in layers])[labels]
    r = (np.rint(rows).astype(int)[:, None] + 37 * material) % tile.shape[0]
    c = (np.rint(cols).astype(int)[None, :] + 53 * material) % tile.shape[1]
    return tile[r, c]
