"""The walker's blob among the changed regions of a frame, and the holes in it.

Other things move too (a door, a second person far off, a flicker), and the walker's own
silhouette can fall apart (a hand, a foot, the head over a thin neck). :func:`select_walker`
keeps the largest component, or, given the walker's last position, the large component
nearest it (so a larger passer-by does not capture the track), then adds the smaller pieces
whose centroids lie within that blob's columns and not far above or below it. :func:`fill_holes` fills enclosed background
up to a size: small holes are clothing that matched the background, large ones are real gaps
(between an arm and the body, between feet that touch).

A :class:`Trail` follows the walker's blob from frame to frame: her usual area (so that a thing
much larger than she is, entering the view, is not taken for her) and where she is expected,
moved on at her own speed while her blob has merged with something else (a person crossing
behind her, a panel passing in front), so that she is the one kept when the two part.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import cv2
import numpy as np

from gaitrs._numbers import real
from gaitrs.errors import InvalidInputError

__all__ = ["Blob", "Trail", "fill_holes", "select_walker"]

MIN_PIECE = 0.02
"""Pieces smaller than this fraction of the walker's main component are dropped."""

PIECE_REACH = 0.25
"""A piece's centroid may lie this fraction of the main component's height above or below it."""

RIVAL = 0.3
"""A component at least this fraction of the largest (or of the walker's usual area, when that
is smaller) may be chosen for being nearer the walker's last position."""

MERGED = 1.6
"""A blob this many times the walker's usual area has merged with something else (:class:`Trail`):
a walker's silhouette varies by about ±15 % over a stride (the tracker's test of a merged
silhouette, against its model's area, uses the same factor)."""

TRAIL_FRAMES = 25
"""The walker's usual area is the median over this many of her last blobs (a second at 25
frames/s); without a blob for as many frames she is forgotten."""

TRAIL_SMOOTHING = 0.3
"""The weight of each frame's centroid step in the walker's velocity (an exponential mean: a
centroid sways with the legs and arms by a few pixels a frame)."""


@dataclass(frozen=True)
class Blob:
    """The walker's silhouette (uint8 ``H × W``, 255 on it), its bounding box
    ``(x, y, width, height)`` and centroid ``(x, y)``."""

    mask: np.ndarray
    box: tuple[int, int, int, int]
    centroid: tuple[float, float]


def _check_mask(mask: np.ndarray) -> None:
    if not isinstance(mask, np.ndarray) or mask.ndim != 2 or mask.dtype != np.uint8:
        raise InvalidInputError(f"the mask must be a uint8 H×W numpy array; got {_describe(mask)}")


def _describe(value: object) -> str:
    return f"{value.dtype} {value.shape}" if isinstance(value, np.ndarray) else type(value).__name__


def select_walker(mask: np.ndarray, previous: tuple[float, float] | None = None, size: float | None = None) -> Blob | None:
    """The walker's blob in a binary mask (uint8 ``H × W``, nonzero = changed); ``None`` when
    empty. ``previous`` is where the walker was (or is expected), ``size`` her usual area in
    pixels (see :data:`RIVAL`). Raises :class:`gaitrs.InvalidInputError` for any other array."""
    _check_mask(mask)
    if previous is not None:
        if len(previous) != 2:
            raise InvalidInputError(f"the walker's last position is (x, y); got {previous!r}")
        previous = (real(previous[0]), real(previous[1]))
    left, top, width, height = cv2.boundingRect(mask)
    if width == 0:
        return None
    crop = mask[top : top + height, left : left + width]
    _, labels, stats, centroids = cv2.connectedComponentsWithStats(crop, connectivity=8)
    areas, centroids = stats[1:, cv2.CC_STAT_AREA], centroids[1:] + (left, top)
    main = int(np.argmax(areas))
    if previous is not None:
        usual = areas[main] if size is None else min(real(size), areas[main])
        rivals = np.flatnonzero(areas >= RIVAL * usual)
        main = int(rivals[np.argmin(np.hypot(*(centroids[rivals] - previous).T))])
    first = left + stats[1 + main, cv2.CC_STAT_LEFT]
    last = first + stats[1 + main, cv2.CC_STAT_WIDTH]
    reach = PIECE_REACH * stats[1 + main, cv2.CC_STAT_HEIGHT]
    high = top + stats[1 + main, cv2.CC_STAT_TOP] - reach
    low = top + stats[1 + main, cv2.CC_STAT_TOP] + stats[1 + main, cv2.CC_STAT_HEIGHT] + reach
    keep = (areas >= MIN_PIECE * areas[main]) & (areas < areas[main])
    keep &= (centroids[:, 0] >= first) & (centroids[:, 0] < last) & (centroids[:, 1] >= high) & (centroids[:, 1] < low)
    keep[main] = True
    chosen = np.flatnonzero(keep)
    walker = np.zeros(mask.shape, np.uint8)
    walker[top : top + height, left : left + width][np.isin(labels, chosen + 1)] = 255
    weights = areas[chosen]
    centroid = tuple(float(c) for c in (centroids[chosen] * weights[:, None]).sum(axis=0) / weights.sum())
    return Blob(walker, cv2.boundingRect(walker), centroid)


class Trail:
    """Where the walker's blob has been: her usual area, the median over her last
    :data:`TRAIL_FRAMES` blobs, and where she is expected in the next frame, her centroid in
    the last frame where her blob stood alone (no larger than :data:`MERGED` times her usual
    area) moved on by her velocity for each frame since."""

    def __init__(self) -> None:
        self.areas: deque[int] = deque(maxlen=TRAIL_FRAMES)
        self.centroid: tuple[float, float] | None = None
        self.velocity: tuple[float, float] | None = None
        self.since = 0

    def size(self) -> float | None:
        """Her usual area in pixels, ``None`` before three blobs."""
        return float(np.median(self.areas)) if len(self.areas) >= 3 else None

    def expected(self) -> tuple[float, float] | None:
        """Where her centroid is expected in the next frame, ``None`` when unknown."""
        if self.centroid is None:
            return None
        vx, vy = self.velocity or (0.0, 0.0)
        return (self.centroid[0] + (self.since + 1) * vx, self.centroid[1] + (self.since + 1) * vy)

    def add(self, blob: Blob | None) -> None:
        """Follows her to this frame's blob (``None``: none was found)."""
        self.since += 1
        if blob is None:
            if self.since > TRAIL_FRAMES:
                self.__init__()
            return
        area, usual = int(np.count_nonzero(blob.mask)), self.size()
        self.areas.append(area)
        if usual is not None and area > MERGED * usual:
            return
        if self.centroid is not None:
            step = ((blob.centroid[0] - self.centroid[0]) / self.since, (blob.centroid[1] - self.centroid[1]) / self.since)
            old = self.velocity or step
            self.velocity = (old[0] + TRAIL_SMOOTHING * (step[0] - old[0]), old[1] + TRAIL_SMOOTHING * (step[1] - old[1]))
        self.centroid, self.since = blob.centroid, 0


def fill_holes(mask: np.ndarray, max_area: float) -> np.ndarray:
    """``mask`` (uint8 ``H × W``, 255 on the blob) with every enclosed background region of at
    most ``max_area`` pixels filled (8-connected blob, so 4-connected holes). Raises
    :class:`gaitrs.InvalidInputError` for any other array."""
    _check_mask(mask)
    max_area = real(max_area)
    x, y, w, h = cv2.boundingRect(mask)
    if w == 0:
        return mask
    crop = np.pad(mask[y : y + h, x : x + w] == 0, 1, constant_values=True).astype(np.uint8)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(crop, connectivity=4)
    outside = labels[0, 0]
    holes = [i for i in range(1, count) if i != outside and stats[i, cv2.CC_STAT_AREA] <= max_area]
    if not holes:
        return mask
    filled = mask.copy()
    filled[y : y + h, x : x + w][np.isin(labels[1:-1, 1:-1], holes)] = 255
    return filled
