"""Differencing by the extraction function of Kuno et al. (1996), method.md §3.

For a current brightness ``a`` and a background brightness ``b`` in 0 … 255::

    f(a, b) = 1 − [2√((a+1)(b+1)) / ((a+1)+(b+1))] · [2√((256−a)(256−b)) / ((256−a)+(256−b))]

Each bracket is a geometric over an arithmetic mean, so ``f(a, a) = 0``, ``0 ≤ f < 1``, and a
change counts relative to how dark (first bracket) or bright (second) the pixel is. For colour
the largest of the channels' values is taken. ``f`` grows as ``a`` moves away from ``b`` either
way, so ``f(a, b) > T`` holds exactly when ``a`` lies outside an interval ``[low(b), high(b)]``:
:func:`unchanged_range` tabulates it, and binarizing a frame is then one ``cv2.inRange``.

>>> round(float(extraction(100, 100)), 12), round(float(extraction(0, 255)), 3)
(0.0, 0.984)
"""

from __future__ import annotations

import numpy as np

from gaitrs._numbers import real
from gaitrs.errors import InvalidInputError

__all__ = ["EXTRACTION_TABLE", "extraction", "extraction_image", "unchanged_range"]


def extraction(a: np.ndarray | float, b: np.ndarray | float) -> np.ndarray:
    """``f(a, b)`` by the formula, float64, for brightnesses in 0 … 255 (arrays broadcast)."""
    a1, b1 = np.asarray(a, np.float64) + 1.0, np.asarray(b, np.float64) + 1.0
    a2, b2 = 257.0 - a1, 257.0 - b1
    return 1.0 - (2.0 * np.sqrt(a1 * b1) / (a1 + b1)) * (2.0 * np.sqrt(a2 * b2) / (a2 + b2))


EXTRACTION_TABLE: np.ndarray = np.maximum(
    extraction(np.arange(256)[:, None], np.arange(256)[None, :]), 0.0
).astype(np.float32)
"""``f(a, b)`` for every pair of grey levels, float32 ``256 × 256`` indexed ``[a, b]`` (rounding
below zero clipped, so ``f(a, a)`` is exactly 0)."""
EXTRACTION_TABLE.flags.writeable = False


def extraction_image(image: np.ndarray, background: np.ndarray) -> np.ndarray:
    """``f`` of a frame against the background, the largest over channels: float32 ``H × W``.
    ``image`` and ``background`` are uint8, ``H × W`` or ``H × W × C`` alike."""
    if image.shape != background.shape or image.dtype != np.uint8 or background.dtype != np.uint8:
        raise InvalidInputError(f"image {image.shape} {image.dtype} and background {background.shape} {background.dtype} must be uint8 of one shape")
    values = EXTRACTION_TABLE.ravel().take(image.astype(np.intp) * 256 + background)
    if values.ndim == 2:
        return values
    largest = values[..., 0].copy()
    for channel in range(1, values.shape[2]):  # channel by channel: 40 times faster than max(axis=2)
        np.maximum(largest, values[..., channel], out=largest)
    return largest


def unchanged_range(threshold: float) -> tuple[np.ndarray, np.ndarray]:
    """For each background level ``b``, the levels ``a`` with ``f(a, b) ≤ threshold`` form the
    interval ``[low[b], high[b]]``: two uint8 arrays of 256 (``b`` itself always inside)."""
    threshold = real(threshold)
    if not (np.isfinite(threshold) and threshold >= 0):
        raise InvalidInputError(f"the extraction threshold must be >= 0; got {threshold}")
    inside = EXTRACTION_TABLE <= min(threshold, 1.0)  # f < 1; and a float32 table overflows past 3.4e38
    levels = np.arange(256)
    low = np.where(inside, levels[:, None], 255).min(axis=0)
    high = np.where(inside, levels[:, None], 0).max(axis=0)
    return low.astype(np.uint8), high.astype(np.uint8)
