"""From a frame source to what the tracker sees, at the processing size: (mask, edges).

:meth:`Observer.prepare` makes one pass over the input to sample frames for the LMedS
background and the automatic threshold (:class:`gaitrs.Segmenter`), and keeps the sampled
frames' silhouettes, from which :func:`estimate_stature` measures the person. Iterating the
observer then streams :class:`Observed` frames: the frame downscaled to the processing size
(frames wider than ``resize`` pixels are shrunk to that width, :data:`DEFAULT_RESIZE`), its
silhouette and its edges. Ready-made silhouettes skip the background and give the silhouette's
boundary as edges. The observer adds the seconds it spends to ``times``'s (a
:class:`gaitrs._timing.StageTimes`) ``decode`` (decoding and downscaling) and ``segmentation``
(silhouette and edges).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from dataclasses import dataclass

import cv2
import numpy as np
from tqdm import tqdm

from gaitrs.background import DEFAULT_SAMPLES, sample_indices
from gaitrs.edges import edge_map
from gaitrs.errors import InvalidInputError
from gaitrs.frames import Frame, FrameSource
from gaitrs._timing import StageTimes
from gaitrs.silhouette import SegmentConfig, Segmenter
from gaitrs.tracking import silhouette_height

__all__ = ["DEFAULT_RESIZE", "STATURE_STRIDE", "Observed", "Observer", "estimate_stature", "processing_size"]

DEFAULT_RESIZE = 640
"""Frames wider than this are downscaled to it before segmentation: a 720p walker (≈ 380 px
tall) becomes ≈ 190 px, where the tracker is accurate and fast, and segmentation costs a
quarter as much."""


STATURE_STRIDE = 2
"""Every this many of the background's sampled frames is segmented to measure the stature
(21 of 41: the median height hardly changes, and each costs a frame's segmentation)."""


@dataclass(frozen=True)
class Observed:
    """One frame as the tracker sees it: its index and time in the input, the BGR image at the
    processing size (a silhouette input drawn as grey), its mask and its edges (uint8, 255 on)."""

    index: int
    time_s: float
    image: np.ndarray
    mask: np.ndarray
    edges: np.ndarray


def processing_size(size: tuple[int, int], resize: int | None) -> tuple[tuple[int, int], float]:
    """The processing (width, height) of frames of ``size`` and its scale; ``resize`` ``None``
    or 0 keeps the input's size, and frames are never enlarged."""
    width, height = size
    if not resize or width <= resize:
        return size, 1.0
    scale = resize / width
    return (resize, max(1, round(height * scale))), scale


def estimate_stature(masks: list[np.ndarray]) -> float | None:
    """The person's stature in pixels: the median silhouette height over the masks that show a
    whole person (not cut by the image's top or bottom, and at least half the tallest, so that
    a stray small blob does not count); ``None`` when none does."""
    heights = [h for mask in masks if (h := silhouette_height(mask)) is not None]
    if not heights:
        return None
    tall = [h for h in heights if h >= max(heights) / 2]
    return float(np.median(tall))


class Observer:
    """Streams :class:`Observed` frames of ``source``; made by :meth:`prepare`."""

    def __init__(self, source: FrameSource, size: tuple[int, int], scale: float, segmenter: Segmenter | None,
                 times: StageTimes) -> None:
        self.source, self.size, self.scale = source, size, scale
        self.segmenter, self.times = segmenter, times

    @classmethod
    def prepare(cls, source: FrameSource, resize: int | None, times: StageTimes, progress: bool = False,
                config: SegmentConfig = SegmentConfig()) -> tuple[Observer, list[np.ndarray]]:
        """An observer of ``source`` and the silhouettes of some frames it sampled (for the
        stature, every :data:`STATURE_STRIDE`-th). One pass over the input, with a progress
        bar if ``progress``."""
        size, scale = processing_size(source.size, resize)
        observer = cls(source, size, scale, None, times)
        samples = observer._samples(progress)
        if source.kind == "silhouettes":
            return observer, [observer._silhouette(image) for image in samples]
        observer.segmenter = Segmenter.from_frames(samples, config)
        masks = [observer.segmenter(image)[0] for image in samples[::STATURE_STRIDE]]
        observer.segmenter.reset()
        return observer, masks

    def _resized(self, image: np.ndarray) -> np.ndarray:
        return image if self.scale == 1.0 else cv2.resize(image, self.size, interpolation=cv2.INTER_AREA)

    def _silhouette(self, image: np.ndarray) -> np.ndarray:
        """A silhouette input frame at the processing size, 255 on the person."""
        if self.scale == 1.0:
            return image
        return np.where(self._resized(image) > 127, 255, 0).astype(np.uint8)

    def _samples(self, progress: bool) -> list[np.ndarray]:
        """:data:`DEFAULT_SAMPLES` frames spread over the range, at the processing size."""
        count = self.source.expected if self.source.expected is not None else sum(1 for _ in self.source)
        wanted = set(sample_indices(count, DEFAULT_SAMPLES))
        images = []
        with tqdm(total=count, desc="background", unit="frame", leave=False, disable=not progress) as bar:
            for frame in self.source.frames_at(wanted):
                images.append(self._resized(frame.image))
                bar.update(frame.index - self.source.start + 1 - bar.n)
        if not images:
            raise InvalidInputError(f"{self.source.path}: no frame decodes from frame {self.source.start} on")
        return images

    def __iter__(self) -> Iterator[Observed]:
        with contextlib.closing(iter(self.source)) as frames:
            while (observed := self._next(frames)) is not None:
                yield observed

    def _next(self, frames: Iterator[Frame]) -> Observed | None:
        """The next frame observed, timed; ``None`` at the end."""
        with self.times.timing("decode"):
            frame = next(frames, None)
            if frame is None:
                return None
            image = self._resized(frame.image) if self.segmenter is not None else self._silhouette(frame.image)
        with self.times.timing("segmentation"):
            if self.segmenter is not None:
                mask, edges = self.segmenter(image)
            else:
                mask, edges, image = image, edge_map(image), cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
        return Observed(frame.index, frame.time_s, image, mask, edges)
