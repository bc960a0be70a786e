"""The overlay video: each frame with the fitted model's outline drawn over it.

Each visible part's outline is drawn one pixel wide in its side's colour (near side
:data:`NEAR_COLOUR`, far side :data:`FAR_COLOUR`, trunk and head :data:`TRUNK_COLOUR`), where
the label image of :func:`gaitrs.render` changes; a text line gives the frame, its status and S,
and names the joints held at an end of their range of motion (:func:`gaitrs.passes.at_limit`):
their angles there are the range's end, not measurements.
The video is mp4 (``mp4v``) where OpenCV can write it, else MJPG ``.avi``.
"""

from __future__ import annotations

import errno
from pathlib import Path

import cv2
import numpy as np

from gaitrs._native import JOINT_NAMES, PART_NAMES, BodyModel, Camera, Pose, draw_label_outline, render
from gaitrs.errors import GaitrsError, OutputError
from gaitrs.frames import video_capture
from gaitrs.passes import at_limit
from gaitrs.results import FrameRecord

__all__ = ["FAR_COLOUR", "NEAR_COLOUR", "TRUNK_COLOUR", "OverlayWriter", "draw_outline", "draw_status"]

NEAR_COLOUR = (0, 215, 255)
"""BGR of the near side's limbs (amber)."""

FAR_COLOUR = (255, 160, 0)
"""BGR of the far side's limbs (azure)."""

TRUNK_COLOUR = (80, 220, 80)
"""BGR of the torso, neck and head (green)."""


def _palette(facing: int) -> np.ndarray:
    """Colour of each label (row 0, background, unused) for a person facing ``facing``."""
    near = "_r" if facing > 0 else "_l"
    colours = np.zeros((len(PART_NAMES) + 1, 3), np.uint8)
    for label, name in enumerate(PART_NAMES, start=1):
        sided = name.endswith(("_l", "_r"))
        colours[label] = (NEAR_COLOUR if name.endswith(near) else FAR_COLOUR) if sided else TRUNK_COLOUR
    return colours


_PALETTES = {facing: _palette(facing) for facing in (1, -1)}

def draw_outline(image: np.ndarray, labels: np.ndarray, facing: int) -> None:
    """Draw, in place on BGR ``image``, the outline of each part of a label image: the pixels
    of a part with a 4-neighbour of another label (or of none) in the image
    (:func:`gaitrs._native.draw_label_outline`, one pass in Rust)."""
    draw_label_outline(image, labels, _PALETTES[facing])


def draw_status(image: np.ndarray, record: FrameRecord, pinned: list[str] | None = None) -> None:
    """Write ``frame N  status  S=…`` on a dark band in the top-left corner of ``image``, in
    place, and ``at limit: …`` with the joints named in ``pinned``."""
    text = f"frame {record.index}  {record.status}" + (f"  S={record.pef:.3f}" if record.pef is not None else "")
    if pinned:
        text += "  at limit: " + " ".join(pinned)
    scale = max(0.4, image.shape[0] / 720)
    (width, height), baseline = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, scale, 1)
    cv2.rectangle(image, (0, 0), (width + 10, height + baseline + 8), (32, 32, 32), cv2.FILLED)
    cv2.putText(image, text, (5, height + 4), cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), 1, cv2.LINE_AA)


class OverlayWriter:
    """Writes the overlay video of frames ``size`` = (width, height) at ``fps`` to
    ``folder/overlay.mp4`` (or ``overlay.avi`` when OpenCV cannot write mp4 here).

    OpenCV's writer does not report a failed write (a full disk, a file-size limit): it logs
    and goes on, leaving a file that does not play. :meth:`close` therefore reads the finished
    file's frame count back (:meth:`verify`), and raises :class:`gaitrs.errors.OutputError` when
    it is not every frame written."""

    def __init__(self, folder: Path, size: tuple[int, int], fps: float) -> None:
        self.frames = 0
        for name, codec in (("overlay.mp4", "mp4v"), ("overlay.avi", "MJPG")):
            self.path = folder / name
            self._writer = cv2.VideoWriter(str(self.path), cv2.VideoWriter_fourcc(*codec), fps, size)
            if self._writer.isOpened():
                return
            self._writer.release()
            self.path.unlink(missing_ok=True)
        raise GaitrsError("OpenCV can write neither mp4v .mp4 nor MJPG .avi video here")

    def write(self, image: np.ndarray, record: FrameRecord, pose: Pose | None, model: BodyModel | None,
              camera: Camera) -> None:
        """Draw ``pose`` (at the frame's own scale) and the status over BGR ``image`` (in
        place) and append it."""
        if pose is not None and model is not None and record.facing is not None:
            draw_outline(image, render(model, pose, camera, record.facing)[1], record.facing)
        pinned = [] if pose is None else [name for name in JOINT_NAMES if at_limit(name, getattr(pose, name))]
        draw_status(image, record, pinned)
        self._writer.write(image)
        self.frames += 1

    def close(self) -> None:
        """Finish the file."""
        self._writer.release()

    def verify(self) -> None:
        """After :meth:`close`: raise :class:`OutputError` unless the file holds every frame
        written."""
        capture = video_capture(self.path)
        try:
            held = int(capture.get(cv2.CAP_PROP_FRAME_COUNT)) if capture.isOpened() else 0
        finally:
            capture.release()
        if held != self.frames:
            raise OutputError(errno.EIO, f"{self.path.name} could not be written whole ({held} of {self.frames} frames "
                                         "readable: is the disk full, or a file-size limit set?)")
