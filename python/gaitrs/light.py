"""A sudden change of the light: frames matched to the background's brightness before differencing.

The LMedS background is one image for the whole sequence, and the extraction function flags any
change of brightness past the noise; when the light changes (a lamp switched on or off, a cloud,
a camera's exposure jumping) every pixel after it differs from the background, and the
silhouette is the whole frame. Most pixels of a frame show the background, so the median over
the frame of each channel's ratio ``(a + 1) / (b + 1)`` to the background measures the light's
change, whatever the walker does; a frame whose ratio is off by more than :data:`TOLERANCE` is
divided by it (:func:`match_light`). The samples the background is computed from are matched
to the one of median brightness first (:func:`match_samples`), so that a change in the middle of
a sequence does not split the background between the two lights. A change that is not one gain
per channel over the whole frame (one lamp of several) is not matched; the pipeline calls a
frame whose silhouette still covers most of it ``no view``.

>>> import numpy as np
>>> background = np.random.default_rng(0).integers(60, 200, (32, 32, 3)).astype(np.uint8)
>>> dimmed = np.rint((background + 1.0) * 0.6 - 1).astype(np.uint8)
>>> int(np.abs(match_light(dimmed, background).astype(int) - background).max())
1
>>> match_light(background, background) is background
True
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

import numpy as np

__all__ = ["GRID", "LIKENESS", "MIN_GAIN", "TOLERANCE", "light_gain", "match_light", "match_samples"]

TOLERANCE = 0.03
"""A frame is matched when a channel's gain is off 1 by more than this. Under it the change
stays within the automatic threshold's noise for most scenes (3 % is 4.5 grey levels at 150),
and a frame of steady light, whose median ratio lies within 0.5 % of 1, is left exactly as it
is."""

MIN_GAIN = 0.15
"""A frame darker than this against the background (a black frame, a covered camera), or
brighter than its inverse, is not matched: no light changes that much, what it shows is not the
scene (and in an image of a few pixels the walker may be most of them)."""

LIKENESS = 0.5
"""A frame is matched only when its grey levels correlate with the reference's by at least this
over the grid: it still shows the scene, in another light (a frame dimmed to 30 % of a synthetic
scene's correlates by 0.8, the scene itself by 0.9, a flat grey frame by 0.03, which matched
would be a silhouette of the background's texture). A scene of no texture at all is never
matched."""

GRID = 8
"""The gain is measured on every this many rows and columns: the median of a 64th of the pixels
(1,728 of a 384×288 frame) is as good, at a 64th of the cost (0.03 ms a frame)."""


@functools.lru_cache(maxsize=8)
def _grid(shape: tuple[int, ...]) -> np.ndarray:
    """The flat positions, in an image of ``shape``, of every :data:`GRID`-th row and column's
    pixels, ``channels × pixels``: ``take`` gathers them at a third of the cost of a strided
    slice's copy (its channels three bytes apart)."""
    channels = shape[2] if len(shape) == 3 else 1
    rows, columns = np.arange(0, shape[0], GRID), np.arange(0, shape[1], GRID)
    pixels = ((rows[:, None] * shape[1] + columns[None, :]) * channels).ravel()
    return np.arange(channels)[:, None] + pixels[None, :]


def _ratios(frame: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Per channel and pixel of the grid, ``(a + 1) / (b + 1)``, ``channels × pixels``."""
    grid = _grid(frame.shape)
    a, b = (np.take(image, grid).astype(np.float32) for image in (frame, reference))
    return (a + 1.0) / (b + 1.0)


def _likeness(frame: np.ndarray, reference: np.ndarray) -> float:
    """The correlation of the two images' grey levels over the grid, 0 where either is flat."""
    a, b = (image[::GRID, ::GRID].astype(np.float32) for image in (frame, reference))
    a, b = (x.mean(axis=2) if x.ndim == 3 else x for x in (a, b))
    a, b = a - a.mean(), b - b.mean()
    spread = float(np.sqrt((a * a).sum() * (b * b).sum()))
    return float((a * b).sum()) / spread if spread > 0 else 0.0


def light_gain(frame: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Each channel's median ratio of ``frame`` to ``reference`` (uint8 images of one shape):
    how much brighter the light is in ``frame``."""
    ratios = _ratios(frame, reference)
    middle = ratios.shape[1] // 2  # the upper median of an even count: np.median costs four times as much
    return np.partition(ratios, middle, axis=1)[:, middle]


def match_light(frame: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """``frame`` in ``reference``'s light: ``(a + 1) / gain − 1`` channel by channel, the gain
    :func:`light_gain`'s, when a channel is off by more than :data:`TOLERANCE` (and none darker
    than :data:`MIN_GAIN` or brighter than its inverse); else ``frame`` itself."""
    gain = light_gain(frame, reference)
    if np.all(np.abs(gain - 1.0) <= TOLERANCE) or np.any(gain < MIN_GAIN) or np.any(gain > 1 / MIN_GAIN):
        return frame
    if _likeness(frame, reference) < LIKENESS:
        return frame
    matched = (frame.astype(np.float32) + 1.0) / (gain if frame.ndim == 3 else gain[0]) - 1.0
    return np.clip(np.rint(matched), 0, 255).astype(np.uint8)


def match_samples(images: Sequence[np.ndarray]) -> list[np.ndarray]:
    """``images`` each matched (:func:`match_light`) to the one of median brightness; as they
    are unless they are two or more non-empty uint8 images of one shape (for the background's
    own checks to refuse)."""
    images = list(images)
    alike = all(isinstance(image, np.ndarray) and image.dtype == np.uint8 and image.shape == images[0].shape
                and image.ndim >= 2 and image.size for image in images)
    if len(images) < 2 or not alike:
        return images
    brightness = [float(np.median(image[::GRID, ::GRID])) for image in images]
    reference = images[int(np.argsort(brightness)[len(images) // 2])]
    return [match_light(image, reference) for image in images]
