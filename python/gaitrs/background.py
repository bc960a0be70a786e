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

__all__ = ["DEFAULT_SAMPLES", "background_and_noise", "background_from_frames", "lmeds", "lmeds_scale", "sample_frames", "sample_indices", "sorting_network"]

DEFAULT_SAMPLES = 41
"""How many frames the background is computed from: evenly spread over the sequence, so that
a walker who stays on a pixel for less than half of it does not enter its background; 41
frames at 384×288 hold 14 MB and take at most about 0.4 s (measured on random frames)."""

_FLOAT32_MAX = float(np.finfo(np.float32).max)

_CHUNK = 1 << 18
"""Pixel-channels sorted at once: bounds the working memory of :func:`lmeds` (about 60 MB at
41 samples) whatever the frame size."""

_NETWORK_LIMIT = 1 << 16
"""uint8 samples are sorted by a sorting network (:func:`_lmeds_columns`: 317 comparators for
41 samples; at 384×288 0.03 s against 0.26 s for a sort per pixel, and 10-15 times faster from
41 to 801 samples) while there are fewer than this many (the window's start must fit the key's
16 bits)."""


def sorting_network(n: int) -> list[tuple[int, int]]:
    """Batcher's odd-even merge sort for ``n`` elements: the comparators ``(i, j)``, ``i < j``,
    each putting the smaller value at ``i``, that sort any ``n`` values applied in order. Made
    for the next power of two, less the comparators reaching past ``n`` (those would compare
    with padding above every value, and leave the values as they are)."""
    size = 1 << max(n - 1, 0).bit_length()
    pairs = []
    merged = 1
    while merged < size:
        step = merged
        while step >= 1:
            for start in range(step % merged, size - step, 2 * step):
                for offset in range(min(step, size - start - step)):
                    low, high = start + offset, start + offset + step
                    if low // (2 * merged) == high // (2 * merged) and high < n:
                        pairs.append((low, high))
            step //= 2
        merged *= 2
    return pairs


def _lmeds_columns(samples: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_lmeds_rows` of uint8 samples laid ``n × m`` (one pixel-channel a column), the
    same numbers: sorted in place by :func:`sorting_network` (each comparator two numpy
    operations over all the columns, instead of a sort per pixel), the window of each column
    found by the smallest key ``range << 16 | first``, the lowest window of the shortest."""
    n, h = samples.shape[0], samples.shape[0] // 2 + 1
    smaller = np.empty(samples.shape[1], np.uint8)
    for i, j in sorting_network(n):
        np.minimum(samples[i], samples[j], out=smaller)
        np.maximum(samples[i], samples[j], out=samples[j])
        samples[i] = smaller
    best, key = np.full(samples.shape[1], np.iinfo(np.uint32).max, np.uint32), np.empty(samples.shape[1], np.uint32)
    for first in range(n - h + 1):
        np.subtract(samples[first + h - 1], samples[first], out=key, dtype=np.uint32)
        key <<= 16
        key |= first
        np.minimum(best, key, out=best)
    first, columns = (best & 0xFFFF).astype(np.intp), np.arange(samples.shape[1])
    location = (samples[first, columns].astype(np.float32) + samples[first + h - 1, columns]) / 2
    return location, (best >> 16).astype(np.float32)


def _lmeds_rows(samples: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """LMedS location of each row of an ``m × n`` array (one pixel-channel's samples a row),
    and the range of its window (twice the root of the least median of squares)."""
    ordered = np.sort(samples, axis=1).astype(np.float32)
    n = ordered.shape[1]
    h = n // 2 + 1
    first = np.argmin(ordered[:, h - 1 :] - ordered[:, : n - h + 1], axis=1)[:, None]
    low = np.take_along_axis(ordered, first, axis=1)[:, 0]
    high = np.take_along_axis(ordered, first + h - 1, axis=1)[:, 0]
    return (low + high) / 2, high - low


def lmeds(samples: np.ndarray) -> np.ndarray:
    """The exact LMedS location along axis 0: ``samples`` is ``n × …`` (n ≥ 1 samples of every
    pixel, or pixel and channel), integers or finite floats within float32's range (else
    :class:`gaitrs.InvalidInputError`); the result is float32 of shape ``…``. Of equally short
    windows the lowest is taken."""
    return lmeds_scale(samples)[0]


def lmeds_scale(samples: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`lmeds`'s location and the LMedS estimate of the samples' spread about it
    (Rousseeuw & Leroy 1987): ``σ = 1.4826 (1 + 5 / (n − 1)) √(min med r²)``, the root being
    half the window's range; a Gaussian's standard deviation for clean samples, and a walker in
    fewer than half of them does not enter it. float32 each, 0 for a single sample."""
    samples = np.asarray(samples)
    if samples.ndim < 1 or samples.shape[0] < 1:
        raise InvalidInputError("lmeds needs at least one sample")
    exact = samples.dtype == np.bool_ or np.issubdtype(samples.dtype, np.integer)
    if not (exact or np.issubdtype(samples.dtype, np.floating)):
        raise InvalidInputError(f"lmeds samples must be integers or floats; got {samples.dtype}")
    if not exact and not np.all(np.abs(samples) <= _FLOAT32_MAX):
        raise InvalidInputError("lmeds samples must be finite numbers within float32's range")
    if samples.dtype == np.uint8 and samples.shape[0] < _NETWORK_LIMIT:
        return _lmeds_uint8(list(samples))
    columns = samples.reshape(samples.shape[0], -1)
    location, spread = np.empty(columns.shape[1], np.float32), np.empty(columns.shape[1], np.float32)
    for begin in range(0, columns.shape[1], _CHUNK):
        chunk = slice(begin, begin + _CHUNK)
        location[chunk], spread[chunk] = _lmeds_rows(columns[:, chunk].T)
    spread *= np.float32(_scale_factor(samples.shape[0]))
    return location.reshape(samples.shape[1:]), spread.reshape(samples.shape[1:])


def _scale_factor(n: int) -> float:
    """From the window's range to :func:`lmeds_scale`'s σ for ``n`` samples (0 for one)."""
    return 0.0 if n < 2 else 1.4826 * (1 + 5 / (n - 1)) / 2


def _lmeds_uint8(images: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """:func:`lmeds_scale` of uint8 samples of one shape, fewer than :data:`_NETWORK_LIMIT`,
    given one array each: each chunk of pixel-channels gathered from them into one buffer, sorted
    there by :func:`_lmeds_columns` (the samples are never stacked: a third of the memory)."""
    pixels = [np.ascontiguousarray(image).reshape(-1) for image in images]
    size = pixels[0].size
    location, spread = np.empty(size, np.float32), np.empty(size, np.float32)
    chunk = np.empty((len(pixels), min(_CHUNK, size)), np.uint8)
    for begin in range(0, size, _CHUNK):
        width = min(_CHUNK, size - begin)
        for row, image in zip(chunk, pixels):
            row[:width] = image[begin : begin + width]
        location[begin : begin + width], spread[begin : begin + width] = _lmeds_columns(chunk[:, :width])
    spread *= np.float32(_scale_factor(len(pixels)))
    shape = np.shape(images[0])
    return location.reshape(shape), spread.reshape(shape)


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
    when the container states no frame count), holding only the sampled frames
    (:meth:`gaitrs.FrameSource.frames_at`)."""
    if source.kind == "silhouettes":
        raise InvalidInputError(f"{source.path}: silhouettes need no background")
    count = source.expected if source.expected is not None else sum(1 for _ in source)
    return [frame.image for frame in source.frames_at(set(sample_indices(count, samples)))]


def background_from_frames(images: Sequence[np.ndarray]) -> np.ndarray:
    """The LMedS background of the given frames (uint8, all one shape, ``H × W`` or
    ``H × W × C``): float32 of that shape."""
    return background_and_noise(images)[0]


def background_and_noise(images: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """:func:`background_from_frames` and each pixel-channel's noise about it, the LMedS scale
    (:func:`lmeds_scale`), float32 each."""
    if len(images) == 0:
        raise InvalidInputError("the background needs at least one frame")
    if any(not isinstance(image, np.ndarray) or image.shape != images[0].shape or image.dtype != np.uint8
           for image in images) or images[0].ndim < 2 or images[0].size == 0:
        raise InvalidInputError("background frames must all be non-empty uint8 numpy arrays of one shape")
    return _lmeds_uint8(images) if len(images) < _NETWORK_LIMIT else lmeds_scale(np.stack(images))
