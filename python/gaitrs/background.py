"""The background image by least median of squares (LMedS), per pixel and channel (method.md §3).

For the samples ``x_1 … x_n`` of one pixel's channel, the background is
``b = argmin_b med_t (x_t − b)²``, the median being the ``h``-th smallest value with
``h = ⌊n/2⌋ + 1`` (Rousseeuw's least median of squares). In one dimension this is exact and
cheap: sort the samples; the ``h``-th smallest ``|x_t − b|`` is smallest when ``b`` is the
midpoint of the window of ``h`` consecutive sorted samples with the smallest range. A walker
covering a pixel in fewer than half the samples therefore leaves no trace in the background.

>>> import numpy as np
>>> float(lmeds(np.array([[10], [12], [11], [200], [250]], np.uint8))[0])
11.0
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from gaitrs.errors import InvalidInputError
from gaitrs.frames import FrameSource

__all__ = ["DEFAULT_SAMPLES", "background_from_frames", "lmeds", "sample_frames", "sample_indices"]

DEFAULT_SAMPLES = 41
"""How many frames the background is computed from: evenly spread over the sequence, so that
a walker who stays on a pixel for less than half of it does not enter its background; 41
frames at 384×288 hold 14 MB and take at most about 0.4 s (measured on random frames)."""

_FLOAT32_MAX = float(np.finfo(np.float32).max)

_CHUNK = 1 << 18
"""Pixel-channels sorted at once: bounds the working memory of :func:`lmeds` (about 60 MB at
41 samples) whatever the frame size."""


def _lmeds_rows(samples: np.ndarray) -> np.ndarray:
    """LMedS location of each row of an ``m × n`` array (one pixel-channel's samples a row)."""
    ordered = np.sort(samples, axis=1).astype(np.float32)
    n = ordered.shape[1]
    h = n // 2 + 1
    first = np.argmin(ordered[:, h - 1 :] - ordered[:, : n - h + 1], axis=1)[:, None]
    low = np.take_along_axis(ordered, first, axis=1)[:, 0]
    high = np.take_along_axis(ordered, first + h - 1, axis=1)[:, 0]
    return (low + high) / 2


def lmeds(samples: np.ndarray) -> np.ndarray:
    """The exact LMedS location along axis 0: ``samples`` is ``n × …`` (n ≥ 1 samples of every
    pixel, or pixel and channel), integers or finite floats within float32's range (else
    :class:`gaitrs.InvalidInputError`); the result is float32 of shape ``…``. Of equally short
    windows the lowest is taken."""
    samples = np.asarray(samples)
    if samples.ndim < 1 or samples.shape[0] < 1:
        raise InvalidInputError("lmeds needs at least one sample")
    exact = samples.dtype == np.bool_ or np.issubdtype(samples.dtype, np.integer)
    if not (exact or np.issubdtype(samples.dtype, np.floating)):
        raise InvalidInputError(f"lmeds samples must be integers or floats; got {samples.dtype}")
    if not exact and not np.all(np.abs(samples) <= _FLOAT32_MAX):
        raise InvalidInputError("lmeds samples must be finite numbers within float32's range")
    rows = samples.reshape(samples.shape[0], -1).T
    out = np.empty(rows.shape[0], np.float32)
    for begin in range(0, rows.shape[0], _CHUNK):
        out[begin : begin + _CHUNK] = _lmeds_rows(rows[begin : begin + _CHUNK])
    return out.reshape(samples.shape[1:])


def sample_indices(count: int, samples: int = DEFAULT_SAMPLES) -> list[int]:
    """``samples`` positions spread evenly over ``0 … count − 1``, first and last included
    (all of them when there are fewer)."""
    if count < 1 or samples < 1:
        raise InvalidInputError(f"need at least one frame and one sample; got {count} frames, {samples} samples")
    if count <= samples:
        return list(range(count))
    if samples == 1:
        return [count // 2]
    return sorted({round(i * (count - 1) / (samples - 1)) for i in range(samples)})


def sample_frames(source: FrameSource, samples: int = DEFAULT_SAMPLES) -> list[np.ndarray]:
    """``samples`` frames' images spread evenly over ``source``'s range: one decoding pass (two
    when the container states no frame count), holding only the sampled frames."""
    if source.kind == "silhouettes":
        raise InvalidInputError(f"{source.path}: silhouettes need no background")
    count = source.expected if source.expected is not None else sum(1 for _ in source)
    wanted = set(sample_indices(count, samples))
    return [frame.image for position, frame in enumerate(source) if position in wanted]


def background_from_frames(images: Sequence[np.ndarray]) -> np.ndarray:
    """The LMedS background of the given frames (uint8, all one shape, ``H × W`` or
    ``H × W × C``): float32 of that shape."""
    if len(images) == 0:
        raise InvalidInputError("the background needs at least one frame")
    if any(not isinstance(image, np.ndarray) or image.shape != images[0].shape or image.dtype != np.uint8
           for image in images) or images[0].ndim < 2 or images[0].size == 0:
        raise InvalidInputError("background frames must all be non-empty uint8 numpy arrays of one shape")
    return lmeds(np.stack(images))
