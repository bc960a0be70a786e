"""Frame input: a video, a folder of frames, or a folder of ready-made silhouettes.

:func:`open_frames` checks the input and returns a :class:`FrameSource`, which streams
:class:`Frame` objects one at a time (memory stays bounded however long the input) and can be
iterated more than once (each pass decodes afresh). Three kinds of input:

``video``
    any file OpenCV decodes (H.264 or VP9 mp4, MJPG avi, animated GIF ...); the frame rate
    is the container's.
``frames``
    a folder of png/jpg/bmp/tif images, in natural order (``2.png`` before ``10.png``).
``silhouettes``
    binary masks, as gait datasets distribute them (a folder, or a video such as an animated
    GIF): frames are uint8 ``H × W``, 255 on the person, and background modelling is skipped.

``kind="auto"`` takes a folder for ``frames`` and a file for ``video``, either of them for
``silhouettes`` when its first frame holds exactly the values {0, 255} or {0, 1} (all channels
equal).

A video that stops decoding before the frame count its container states (a truncated or
damaged file) yields what decodes; the pass then sets :attr:`FrameSource.truncation`, whose
``str`` is one line for the user. A folder stops the same way at its first file that is not an
image or not of the first frame's size.

>>> import tempfile, cv2, numpy as np
>>> folder = tempfile.mkdtemp()
>>> for i in (1, 2, 10):
...     _ = cv2.imwrite(f"{folder}/{i}.png", np.full((4, 6, 3), i, np.uint8))
>>> source = open_frames(folder, start=1)
>>> source.kind, source.size, source.fps, [int(f.image[0, 0, 0]) for f in source]
('frames', (6, 4), 25.0, [2, 10])
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Collection, Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["DEFAULT_FPS", "FPS_RANGE", "IMAGE_SUFFIXES", "KINDS", "Frame", "FrameSource", "Truncation", "open_frames"]

DEFAULT_FPS = 25.0
"""Frames per second of a folder, or of a video whose container states no usable rate: the
rate of the paper's SOTON and NLPR sequences (and of PAL video)."""

FPS_RANGE = (0.01, 10_000.0)
"""The frame rates ``open_frames(fps=...)`` accepts: a frame every 100 s to a high-speed camera's
10,000 a second (what the overlay video's writer takes)."""

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff")
"""File endings a folder of frames may hold; other files in it are ignored."""

KINDS = ("auto", "video", "frames", "silhouettes")
"""The values ``open_frames(kind=...)`` accepts."""


@dataclass(frozen=True)
class Frame:
    """One input frame: its index in the whole input (counting from 0, whatever ``start``),
    its time, and the image: BGR uint8 ``H × W × 3``, or for silhouettes uint8 ``H × W`` with
    255 on the person."""

    index: int
    time_s: float
    image: np.ndarray


@dataclass(frozen=True)
class Truncation:
    """Where an input stopped: the first frame that could not be used, of ``expected``; for a
    folder, ``reason`` says what was wrong with it (``None`` for a video that stopped decoding)."""

    path: Path
    stopped_at: int
    expected: int
    reason: str | None = None

    def __str__(self) -> str:
        if self.reason is not None:
            return (f"{self.path.name}: frame {self.stopped_at} of {self.expected} {self.reason}; "
                    "the frames before it were used")
        return (
            f"{self.path.name}: decoding stopped at frame {self.stopped_at} of {self.expected} "
            "(the file is truncated or damaged); the frames before it were used"
        )


def _natural_key(path: Path) -> list[int | str]:
    """Sort key putting ``frame2`` before ``frame10``."""
    return [int(part) if part.isdigit() else part.lower() for part in re.split(r"(\d+)", path.name)]


def _is_binary(image: np.ndarray) -> bool:
    """True when the image holds exactly the values {0, 255} or {0, 1}, all its channels equal
    (a black frame is not taken for an empty silhouette)."""
    if image.ndim == 3 and not (np.array_equal(image[..., 0], image[..., 1]) and np.array_equal(image[..., 0], image[..., 2])):
        return False
    values = set(np.unique(image).tolist())
    return values in ({0, 255}, {0, 1})


def _as_silhouette(image: np.ndarray) -> np.ndarray:
    """A mask image as uint8 ``H × W``, 255 on the person: above half its format's range (so
    {0, 1} masks and slightly lossy {0, 255} ones both read right)."""
    grey = image if image.ndim == 2 else image[..., 0]
    return np.where(grey > (0 if grey.max() <= 1 else 127), 255, 0).astype(np.uint8)


def _read_image(path: Path) -> np.ndarray:
    image = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if image is None:
        raise InvalidInputError(f"{path}: not an image OpenCV can read")
    return image


class FrameSource:
    """The frames of one input over the range ``[start, end)``; see :func:`open_frames`.

    Attributes:
        path: the input.
        kind: ``video``, ``frames`` or ``silhouettes``.
        fps: frames per second.
        size: (width, height) in pixels.
        start, end: the range of frame indices; ``end`` is ``None`` for "to the last frame".
        expected: frames in the range as far as the input says (a folder's files, a
            container's frame count), ``None`` when a video's container does not say.
        truncation: set by a pass that stopped early (a damaged video), else ``None``.
    """

    def __init__(self, path: Path, kind: str, fps: float, size: tuple[int, int], start: int, end: int | None,
                 files: list[Path] | None, total: int | None) -> None:
        self.path, self.kind, self.fps, self.size = path, kind, fps, size
        self.start, self.end = start, end
        self._files, self._total = files, total
        last = total if end is None or total is None else min(end, total)
        self.expected: int | None = None if last is None else max(0, last - start)
        self.truncation: Truncation | None = None

    def __iter__(self) -> Iterator[Frame]:
        return self._frames(self._folder() if self._files is not None else self._video())

    def frames_at(self, positions: Collection[int]) -> Iterator[Frame]:
        """One pass over the range yielding only the frames at ``positions`` (0 is the range's
        first frame), in order. A video's other frames are decoded but not converted to images
        (a third of the cost); a folder's are still read, so that the pass stops (and sets
        :attr:`truncation`) where a whole pass would."""
        if self._files is not None:
            return (frame for position, frame in enumerate(self) if position in positions)
        return self._frames(self._video(positions))

    def _frames(self, frames: Iterator[tuple[int, np.ndarray]]) -> Iterator[Frame]:
        for index, image in frames:
            image = _as_silhouette(image) if self.kind == "silhouettes" else image
            yield Frame(index, index / self.fps, image)

    def __len__(self) -> int:
        """Frames in the range; a video whose container states no count raises TypeError."""
        if self.expected is None:
            raise TypeError(f"{self.path.name}: its container does not state a frame count")
        return self.expected

    def _folder(self) -> Iterator[tuple[int, np.ndarray]]:
        """The folder's frames up to the first that is not an image or not of the first's size,
        where :attr:`truncation` is set, as for a damaged video."""
        assert self._files is not None
        self.truncation = None
        stop = len(self._files) if self.end is None else min(self.end, len(self._files))
        for index in range(self.start, stop):
            file = self._files[index]
            image = cv2.imread(str(file), cv2.IMREAD_COLOR)
            if image is None:
                self.truncation = Truncation(self.path, index, len(self._files), f"({file.name}) is not an image OpenCV can read")
                return
            if (image.shape[1], image.shape[0]) != self.size:
                self.truncation = Truncation(
                    self.path, index, len(self._files),
                    f"({file.name}) is {image.shape[1]}×{image.shape[0]}, not the first frame's {self.size[0]}×{self.size[1]}",
                )
                return
            yield index, image

    def _video(self, positions: Collection[int] | None = None) -> Iterator[tuple[int, np.ndarray]]:
        """The video's frames in the range, or only those at ``positions`` in it (the others
        grabbed: decoded, not converted)."""
        self.truncation = None
        capture = video_capture(self.path)
        try:
            index = 0
            while index < self.start and capture.grab():
                index += 1
            while (self.end is None or index < self.end) and index >= self.start:
                if positions is None or index - self.start in positions:
                    ok, image = capture.read()
                    if not ok:
                        break
                    yield index, image
                elif not capture.grab():
                    break
                index += 1
            if self._total is not None and index < (self._total if self.end is None else min(self.end, self._total)):
                self.truncation = Truncation(self.path, index, self._total)
        finally:
            capture.release()


def video_capture(path: Path) -> cv2.VideoCapture:
    """A capture of ``path`` by FFmpeg, where this OpenCV has it, decoding in one thread. OpenCV's
    other backends, tried in turn when FFmpeg cannot open a file, print their own complaints
    about a damaged one to stderr (raw bytes of it among them), which no log level silences.

    **Decision:** one decoding thread, not FFmpeg's one per core: the pipeline decodes in a
    thread of its own beside the tracker, and FFmpeg's threads only add CPU time (0.17 against
    0.14 ms a frame for 384×288 mp4v, 2.0 against 1.6 ms for 720p H.264; the same pixels)."""
    if cv2.videoio_registry.hasBackend(cv2.CAP_FFMPEG):
        return cv2.VideoCapture(str(path), cv2.CAP_FFMPEG, [cv2.CAP_PROP_N_THREADS, 1])
    return cv2.VideoCapture(str(path))


def _container_fps(capture: cv2.VideoCapture) -> float:
    fps = capture.get(cv2.CAP_PROP_FPS)
    return float(fps) if math.isfinite(fps) and 0 < fps <= 1000 else DEFAULT_FPS


def _open_video(path: Path, kind: str, start: int, end: int | None) -> FrameSource:
    capture = video_capture(path)
    try:
        if not capture.isOpened():
            raise InvalidInputError(f"{path}: not a video OpenCV can read (or damaged before its first frame)")
        ok, first = capture.read()
        if not ok:
            raise InvalidInputError(f"{path}: the video holds no frames that decode")
        count = int(capture.get(cv2.CAP_PROP_FRAME_COUNT))
        fps = _container_fps(capture)
    finally:
        capture.release()
    if kind == "auto":
        kind = "silhouettes" if _is_binary(first) else "video"
    size = (first.shape[1], first.shape[0])
    return FrameSource(path, kind, fps, size, start, end, None, count if count > 0 else None)


def _open_folder(path: Path, kind: str, fps: float, start: int, end: int | None) -> FrameSource:
    files = sorted((p for p in path.iterdir() if p.suffix.lower() in IMAGE_SUFFIXES and p.is_file()), key=_natural_key)
    if not files:
        raise InvalidInputError(f"{path}: the folder holds no {'/'.join(s[1:] for s in IMAGE_SUFFIXES)} frames")
    first = _read_image(files[0])
    if kind == "auto":
        kind = "silhouettes" if _is_binary(first) else "frames"
    if kind == "video":
        raise InvalidInputError(f"{path} is a folder, not a video")
    size = (first.shape[1], first.shape[0])
    return FrameSource(path, kind, fps, size, start, end, files, len(files))


def open_frames(
    path: str | os.PathLike[str],
    kind: str = "auto",
    start: int = 0,
    end: int | None = None,
    fps: float | None = None,
) -> FrameSource:
    """Open a video, a folder of frames or a folder of silhouettes (see the module doc).

    Args:
        path: the video file or the folder.
        kind: one of :data:`KINDS`.
        start, end: read frames ``start ≤ index < end`` (``end=None``: to the last one).
        fps: frames per second (within :data:`FPS_RANGE`); ``None`` takes the container's, or
            :data:`DEFAULT_FPS`.

    Raises:
        InvalidInputError: no such file or folder, not a video OpenCV reads, no frames (also
            when ``start`` is past the last frame), a bad range, kind or fps. A folder's frame
            of another size, or one that does not read, ends iteration there (``truncation``).
    """
    path = Path(path)
    if kind not in KINDS:
        raise InvalidInputError(f"kind must be one of {', '.join(KINDS)}; got {kind!r}")
    if start < 0 or (end is not None and end <= start):
        raise InvalidInputError(f"the frame range must have 0 <= start < end; got start={start}, end={end}")
    if fps is not None and not (FPS_RANGE[0] <= fps <= FPS_RANGE[1]):
        raise InvalidInputError(f"fps must be positive, {FPS_RANGE[0]:g} to {FPS_RANGE[1]:g}; got {fps}")
    if not path.exists():
        raise InvalidInputError(f"{path}: no such file or folder")
    if path.is_dir():
        source = _open_folder(path, kind, fps or DEFAULT_FPS, start, end)
    else:
        source = _open_video(path, kind, start, end)
        if fps is not None:
            source.fps = fps
    if source.expected == 0:
        raise InvalidInputError(f"{path}: no frames from {start} on (it holds {source._total})")
    return source
