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

import statistics
from collections import deque
from dataclasses import dataclass

import cv2
import numpy as np

from gaitrs._numbers import real
from gaitrs.errors import InvalidInputError

__all__ = ["Blob", "Trail", "fill_holes", "select_walker", "walker_in_box", "walker_in_crop"]

MIN_PIECE = 0.02
"""Pieces smaller than this fraction of the walker's main component are dropped."""

PIECE_REACH = 1.0
"""A piece's centroid may lie this fraction of the main component's height above or below it:
a whole height, so that a walker broken at the waist by clothes close in colour to the wall
keeps her legs below her torso, or her torso above her legs (a person stands on her feet).
Measured on ``benchmarks/foreign_segmentation.py``'s 24 walks, 0.25 / 0.5 / 1.0: the stature
within 5 % of the truth on 21 / 21 / 23 of them, the masks' IoU median 0.899 each, 5th
percentile 0.455 / 0.492 / 0.519; through ``gaitrs track`` (``benchmarks/foreign_accuracy.py``),
0.25 / 1.0: legs 11.1 / 11.0° and 9.3 / 9.5° (near / far), pelvis 5.99 and 3.56 px."""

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


def _label_type(shape: tuple[int, int], connectivity: int) -> int:
    """16-bit labels where as many as an image of ``shape`` can hold fit: OpenCV readies its
    statistics for every label the image could hold, and 16-bit ones take half the time (60
    against 120 µs for a walker's 180 × 90 box)."""
    height, width = shape
    most = ((height + 1) // 2) * ((width + 1) // 2) if connectivity == 8 else (height * width + 1) // 2
    return cv2.CV_16U if most < _MOST_16U else cv2.CV_32S


_MOST_16U = int(np.iinfo(np.uint16).max)


def _components(binary: np.ndarray, connectivity: int) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """``cv2.connectedComponentsWithStats``, with labels of :func:`_label_type`."""
    return cv2.connectedComponentsWithStats(binary, connectivity=connectivity, ltype=_label_type(binary.shape, connectivity))


def select_walker(mask: np.ndarray, previous: tuple[float, float] | None = None, size: float | None = None) -> Blob | None:
    """The walker's blob in a binary mask (uint8 ``H × W``, nonzero = changed); ``None`` when
    empty. ``previous`` is where the walker was (or is expected), ``size`` her usual area in
    pixels (see :data:`RIVAL`). Raises :class:`gaitrs.InvalidInputError` for any other array."""
    _check_mask(mask)
    if previous is not None:
        if len(previous) != 2:
            raise InvalidInputError(f"the walker's last position is (x, y); got {previous!r}")
        previous = (real(previous[0]), real(previous[1]))
    box = cv2.boundingRect(mask)
    return walker_in_box(mask, box, previous, size) if box[2] else None


def walker_in_box(mask: np.ndarray, box: tuple[int, int, int, int], previous: tuple[float, float] | None,
                  size: float | None = None) -> Blob:
    """:func:`select_walker` of ``mask`` (checked) whose nonzero pixels' bounding box, not
    empty, is ``box`` (``cv2.boundingRect``); only that box is looked at."""
    left, top, width, height = box
    return walker_in_crop(mask[top : top + height, left : left + width], (left, top), mask.shape, previous, size)


def walker_in_crop(crop: np.ndarray, origin: tuple[int, int], shape: tuple[int, int],
                   previous: tuple[float, float] | None, size: float | None = None) -> Blob:
    """:func:`walker_in_box` of a mask of ``shape`` that is ``crop`` from ``origin`` ``(x, y)``
    on and 0 elsewhere, ``crop`` the bounding box of its nonzero pixels (the mask need not be
    made). Most crops hold one component, the walker (92 % of those of the benchmark video,
    benchmarks/pipeline_speed.py): counted by labelling alone, its statistics are the crop's
    row and column sums (55 µs a crop, against 58 for OpenCV's statistics alone)."""
    left, top = origin
    height, width = crop.shape
    size = None if size is None else real(size)
    walker = np.zeros(shape, np.uint8)
    region = walker[top : top + height, left : left + width]
    if cv2.connectedComponents(crop, connectivity=8, ltype=_label_type(crop.shape, 8))[0] == 2:
        cv2.threshold(crop, 0, 255, cv2.THRESH_BINARY, dst=region)  # 255 where > 0
        area, (x, y) = _statistics(region)
        return Blob(walker, (left, top, width, height), _weighted_mean([(x + left, y + top)], [area]))
    box, centroid = _paint_walker(region, crop, origin, previous, size)
    return Blob(walker, box, centroid)


def _paint_walker(region: np.ndarray, crop: np.ndarray, origin: tuple[int, int],
                  previous: tuple[float, float] | None, size: float | None) -> tuple[tuple[int, int, int, int], tuple[float, float]]:
    """The walker's components among several in ``crop`` (at ``origin``), painted 255 into
    ``region`` (of its shape); their bounding box and centroid. Chosen among in plain Python
    (numpy's overhead per call exceeds the work), the same sums in the same order."""
    left, top = origin
    _, labels, stats, centroids = _components(crop, 8)
    stats, centroids = stats[1:].tolist(), centroids[1:].tolist()
    areas = [row[cv2.CC_STAT_AREA] for row in stats]
    xs, ys = [x + left for x, _ in centroids], [y + top for _, y in centroids]
    main = areas.index(max(areas))
    if previous is not None:
        usual = areas[main] if size is None else min(size, areas[main])
        rivals = [i for i, area in enumerate(areas) if area >= RIVAL * usual]
        if len(rivals) > 1:
            near = np.hypot(np.array(xs)[rivals] - previous[0], np.array(ys)[rivals] - previous[1])
            main = rivals[int(np.argmin(near))]
    x, y, w, h = stats[main][:4]
    first, last = left + x, left + x + w
    high, low = top + y - PIECE_REACH * h, top + y + h + PIECE_REACH * h
    chosen = [i for i, area in enumerate(areas) if i == main or (
        MIN_PIECE * areas[main] <= area < areas[main] and first <= xs[i] < last and high <= ys[i] < low)]
    region[...] = _painted(labels, np.array(chosen) + 1)
    centroid = _weighted_mean([(xs[i], ys[i]) for i in chosen], [areas[i] for i in chosen])
    return _union([stats[i] for i in chosen], left, top), centroid


def _statistics(painted: np.ndarray) -> tuple[int, tuple[float, float]]:
    """The area and centroid ``(x, y)`` of the pixels of ``painted`` (uint8, 255 or 0): from
    the sums of its columns and rows, whole numbers (each pixel counted 255 times, which the
    centroid's division cancels exactly), as OpenCV's statistics sum the pixels' coordinates
    and divide by the area once."""
    columns = cv2.reduce(painted, 0, cv2.REDUCE_SUM, dtype=cv2.CV_32S)[0]
    rows = cv2.reduce(painted, 1, cv2.REDUCE_SUM, dtype=cv2.CV_32S)[:, 0]
    area = int(columns.sum())
    return area // 255, (int(columns @ np.arange(columns.size)) / area, int(rows @ np.arange(rows.size)) / area)


def _weighted_mean(points: list[tuple[float, float]], weights: list[int]) -> tuple[float, float]:
    """The mean of ``points`` weighted, summed in order (as numpy sums an array's rows)."""
    sum_x = sum_y = 0.0
    for (x, y), weight in zip(points, weights):
        sum_x, sum_y = sum_x + x * weight, sum_y + y * weight
    total = sum(weights)
    return sum_x / total, sum_y / total


def _painted(labels: np.ndarray, chosen: np.ndarray) -> np.ndarray:
    """255 where ``labels`` is one of ``chosen``, else 0 (uint8): a comparison for one label
    (most frames), a table look-up for more."""
    if len(chosen) == 1 and labels.size > 4:  # (OpenCV takes a 1 × 1 array for a scalar)
        return cv2.compare(labels, int(chosen[0]), cv2.CMP_EQ)
    painted = np.zeros(int(labels.max()) + 1, np.uint8)
    painted[chosen] = 255
    return painted.take(labels)


def _union(stats: list[list[int]], left: int, top: int) -> tuple[int, int, int, int]:
    """The bounding box ``(x, y, width, height)`` of components with these statistics (rows of
    OpenCV's), in a crop at ``(left, top)``."""
    x0, y0 = min(row[cv2.CC_STAT_LEFT] for row in stats), min(row[cv2.CC_STAT_TOP] for row in stats)
    x1 = max(row[cv2.CC_STAT_LEFT] + row[cv2.CC_STAT_WIDTH] for row in stats)
    y1 = max(row[cv2.CC_STAT_TOP] + row[cv2.CC_STAT_HEIGHT] for row in stats)
    return left + x0, top + y0, x1 - x0, y1 - y0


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
        """Her usual area in pixels, ``None`` before three blobs (``statistics.median``: as
        ``np.median``, a twentieth of the time on so few)."""
        return float(statistics.median(self.areas)) if len(self.areas) >= 3 else None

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
        x, y, w, h = blob.box
        area, usual = cv2.countNonZero(blob.mask[y : y + h, x : x + w]), self.size()
        self.areas.append(area)
        if usual is not None and area > MERGED * usual:
            return
        if self.centroid is not None:
            step = ((blob.centroid[0] - self.centroid[0]) / self.since, (blob.centroid[1] - self.centroid[1]) / self.since)
            old = self.velocity or step
            self.velocity = (old[0] + TRAIL_SMOOTHING * (step[0] - old[0]), old[1] + TRAIL_SMOOTHING * (step[1] - old[1]))
        self.centroid, self.since = blob.centroid, 0


def fill_holes(mask: np.ndarray, max_area: float, box: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """``mask`` (uint8 ``H × W``, 255 on the blob) with every enclosed background region of at
    most ``max_area`` pixels filled (8-connected blob, so 4-connected holes). ``box``, when
    given, is the blob's bounding box (``cv2.boundingRect``), found here otherwise. Raises
    :class:`gaitrs.InvalidInputError` for any other array.

    The background 4-connected to the box's surroundings is flooded away; what is left is the
    holes, all filled at once when together they are small enough, else each by its area."""
    _check_mask(mask)
    max_area = real(max_area)
    x, y, w, h = cv2.boundingRect(mask) if box is None else box
    if w == 0:
        return mask
    empty = cv2.threshold(mask[y : y + h, x : x + w], 0, 255, cv2.THRESH_BINARY_INV)[1]  # 255 where 0
    background = cv2.copyMakeBorder(empty, 1, 1, 1, 1, cv2.BORDER_CONSTANT, value=255)
    cv2.floodFill(background, None, (0, 0), 0, flags=4)
    holes = background[1:-1, 1:-1]
    area = cv2.countNonZero(holes)
    if area == 0:
        return mask
    if not area <= max_area:  # (NaN: none is small)
        _, labels, stats, _ = _components(holes, 4)
        small = np.flatnonzero(stats[1:, cv2.CC_STAT_AREA] <= max_area) + 1
        holes = _painted(labels, small) if small.size else np.zeros_like(holes)
    filled = mask.copy()
    region = filled[y : y + h, x : x + w]
    np.bitwise_or(region, holes, out=region)
    return filled
