"""FFmpeg's and OpenCV's own messages silenced, as the commands do: the line gaitrs prints about
a damaged file or a failed write says what happened. ``OPENCV_FFMPEG_LOGLEVEL`` (e.g. 16) and
``OPENCV_LOG_LEVEL`` (e.g. ``WARNING``), when set, are left to speak."""

from __future__ import annotations

import os

import cv2

__all__ = ["silence_opencv"]


def silence_opencv() -> None:
    """Silence FFmpeg and OpenCV in this process, unless their environment variables are set."""
    os.environ.setdefault("OPENCV_FFMPEG_LOGLEVEL", "-8")
    if "OPENCV_LOG_LEVEL" not in os.environ:
        cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)
