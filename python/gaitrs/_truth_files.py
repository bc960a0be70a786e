"""A rendered walk written to disk with its truth: the video, the true silhouettes, ``truth.csv``
(the true pose of every frame in the columns of ``pose.csv``) and a JSON description, each file
whole or not at all. Shared by :mod:`gaitrs.synth` and :mod:`gaitrs.foreign`."""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable
from pathlib import Path

import cv2
import numpy as np

from gaitrs._atomic import atomic_path
from gaitrs.errors import GaitrsError, InvalidInputError
from gaitrs.posecsv import PoseRow, write_pose_csv

__all__ = ["frame_status", "video_fourcc", "write_rendered"]

CODECS = {".mp4": "mp4v", ".avi": "MJPG", ".mkv": "MJPG"}
"""The codec written for each video file ending."""


def frame_status(mask: np.ndarray) -> str:
    """A rendered frame's status from its true mask: ``outside`` (nothing of the walker in
    view), ``partial`` (cut by the image's border) or ``visible`` (wholly inside)."""
    if not mask.any():
        return "outside"
    border = mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any()
    return "partial" if border else "visible"


def video_fourcc(video: Path) -> int:
    """The FourCC OpenCV writes ``video`` with; InvalidInputError for an ending it cannot."""
    if video.suffix.lower() not in CODECS:
        raise InvalidInputError(f"video must end in {', '.join(CODECS)}; got {video.name}")
    return cv2.VideoWriter_fourcc(*CODECS[video.suffix.lower()])


def write_rendered(out: Path, video_name: str, frames: Iterable, fps: float, size: tuple[int, int],
                   masks: Path | None, description: tuple[str, Callable[[int], dict]]) -> tuple[Path, Path, Path, int]:
    """Write ``frames`` (each with ``index``, ``time_s``, ``image``, ``mask``, ``pose`` and
    ``status``) into ``out``: the video ``video_name`` at ``fps`` and ``size`` (width, height),
    each mask as ``masks/NNNNNN.png`` unless ``masks`` is ``None``, ``truth.csv``, and
    ``description = (file name, make)`` with ``make(frames written)``'s JSON. Returns the video,
    truth and description paths and the number of frames."""
    out.mkdir(parents=True, exist_ok=True)
    video = out / video_name
    fourcc = video_fourcc(video)
    if masks is not None:
        masks.mkdir(exist_ok=True)
    rows: list[PoseRow] = []
    with atomic_path(video) as temporary:
        writer = cv2.VideoWriter(str(temporary), fourcc, fps, size)
        if not writer.isOpened():
            raise GaitrsError(f"OpenCV cannot write {video.suffix} video here")
        try:
            for frame in frames:
                writer.write(frame.image)
                rows.append(PoseRow(frame.index, frame.time_s, frame.pose, None, frame.status))
                if masks is not None:
                    with atomic_path(masks / f"{frame.index:06d}.png") as png:
                        if not cv2.imwrite(str(png), frame.mask):
                            raise GaitrsError(f"cannot write {png}")
        finally:
            writer.release()
    truth, (name, make) = out / "truth.csv", description
    write_pose_csv(truth, rows)
    with atomic_path(out / name) as temporary:
        temporary.write_text(json.dumps(make(len(rows)), indent=2) + "\n")
    return video, truth, out / name, len(rows)
