"""Reading what ``gaitrs track`` wrote, and a labels file.

A track folder holds ``pose.csv`` (method.md §7) and, beside it, ``summary.json`` whose
``"body_model"`` object gives the fitted body model's ``"stature"`` (input pixels) and
``"width"`` (``"model"`` is read too), and whose ``"passes"`` give each walking pass's
``"frames": [first, last]``. A folder without ``summary.json``, or one whose summary gives no
model, still has dynamic features; only its static ones are unknown. Without passes in the
summary, the passes are the runs of frames with a pose (:func:`.passes.split_passes`). The labels file is a CSV with the header ``sequence,subject``, where
``sequence`` is a track folder's name.
"""

from __future__ import annotations

import csv
import json
import math
import os
from collections.abc import Iterable
from pathlib import Path

from gaitrs.errors import InvalidInputError

__all__ = [
    "LABEL_COLUMNS",
    "MODEL_KEYS",
    "POSE_FILE",
    "SUMMARY_FILE",
    "find_track_dirs",
    "read_body_model",
    "read_labels",
    "read_pass_frames",
]

POSE_FILE = "pose.csv"
SUMMARY_FILE = "summary.json"
LABEL_COLUMNS = ("sequence", "subject")
MODEL_KEYS = ("body_model", "model")
"""Where in ``summary.json`` the body model may be, in the order looked at."""


def find_track_dirs(paths: Iterable[str | os.PathLike[str]]) -> list[Path]:
    """The track folders named by ``paths``: each path is one (it holds ``pose.csv``) or holds
    them (its sub-folders that hold ``pose.csv``, in name order). Names must not repeat."""
    found: list[Path] = []
    for path in map(Path, paths):
        if not path.is_dir():
            raise InvalidInputError(f"{path}: not a folder")
        inside = [path] if (path / POSE_FILE).is_file() else sorted(p for p in path.iterdir() if (p / POSE_FILE).is_file())
        if not inside:
            raise InvalidInputError(f"{path}: holds no {POSE_FILE}, nor do its sub-folders")
        found.extend(inside)
    names = [p.name for p in found]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise InvalidInputError(f"two track folders are both called {repeated[0]!r}: sequence names must be unique")
    return found


def _summary(track_dir: str | os.PathLike[str]) -> dict:
    """``track_dir/summary.json`` as a dict; empty when there is none."""
    path = Path(track_dir) / SUMMARY_FILE
    if not path.is_file():
        return {}
    try:
        summary = json.loads(path.read_text("utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise InvalidInputError(f"{path}: not JSON ({error})") from None
    return summary if isinstance(summary, dict) else {}


def read_body_model(track_dir: str | os.PathLike[str]) -> tuple[float, float] | None:
    """(stature, width) from ``track_dir/summary.json``'s body model, ``None`` when the file or
    the model is absent."""
    summary = _summary(track_dir)
    model = next((summary[key] for key in MODEL_KEYS if isinstance(summary.get(key), dict)), None)
    if model is None or not all(isinstance(model.get(k), (int, float)) for k in ("stature", "width")):
        return None
    stature, width = float(model["stature"]), float(model["width"])
    if not (math.isfinite(stature) and math.isfinite(width) and stature > 0 and width > 0):
        raise InvalidInputError(f"{Path(track_dir) / SUMMARY_FILE}: the model's stature and width must be positive")
    return stature, width


def read_pass_frames(track_dir: str | os.PathLike[str]) -> list[tuple[int, int]] | None:
    """The (first, last) frames of each walking pass in ``track_dir/summary.json``, ``None``
    when it lists none."""
    passes = _summary(track_dir).get("passes")
    if not isinstance(passes, list) or not passes:
        return None
    spans = []
    for entry in passes:
        frames = entry.get("frames") if isinstance(entry, dict) else None
        if not (isinstance(frames, list) and len(frames) == 2 and all(isinstance(f, int) for f in frames)):
            raise InvalidInputError(f"{Path(track_dir) / SUMMARY_FILE}: a pass without \"frames\": [first, last]")
        spans.append((frames[0], frames[1]))
    return spans


def read_labels(path: str | os.PathLike[str]) -> dict[str, str]:
    """Sequence name → subject, from a CSV with the header ``sequence,subject``."""
    try:
        with open(path, newline="", encoding="utf-8") as source:
            rows = list(csv.reader(source))
    except FileNotFoundError:
        raise InvalidInputError(f"{path}: no such labels file") from None
    if not rows or tuple(field.strip() for field in rows[0]) != LABEL_COLUMNS:
        raise InvalidInputError(f"{path}: the header must be {','.join(LABEL_COLUMNS)}")
    labels: dict[str, str] = {}
    for number, row in enumerate(rows[1:], start=2):
        if not any(field.strip() for field in row):
            continue
        if len(row) != 2 or not row[0].strip() or not row[1].strip():
            raise InvalidInputError(f"{path}, line {number}: expected a sequence and a subject")
        sequence, subject = row[0].strip(), row[1].strip()
        if labels.get(sequence, subject) != subject:
            raise InvalidInputError(f"{path}, line {number}: {sequence!r} is labelled twice, differently")
        labels[sequence] = subject
    return labels
