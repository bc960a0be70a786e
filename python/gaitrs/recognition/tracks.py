"""Reading what ``gaitrs track`` wrote, and a labels file.

A track folder holds ``pose.csv`` (method.md §7) and, beside it, ``summary.json`` whose
``"model"`` object gives the fitted body model's ``"stature"`` (px) and ``"width"``. A folder
without ``summary.json``, or one whose summary gives no model, still has dynamic features; only
its static ones are unknown. The labels file is a CSV with the header ``sequence,subject``, where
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

__all__ = ["LABEL_COLUMNS", "POSE_FILE", "SUMMARY_FILE", "find_track_dirs", "read_body_model", "read_labels"]

POSE_FILE = "pose.csv"
SUMMARY_FILE = "summary.json"
LABEL_COLUMNS = ("sequence", "subject")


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


def read_body_model(track_dir: str | os.PathLike[str]) -> tuple[float, float] | None:
    """(stature, width) from ``track_dir/summary.json``'s ``"model"``, ``None`` when the file or
    the model is absent."""
    path = Path(track_dir) / SUMMARY_FILE
    if not path.is_file():
        return None
    try:
        summary = json.loads(path.read_text("utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise InvalidInputError(f"{path}: not JSON ({error})") from None
    model = summary.get("model") if isinstance(summary, dict) else None
    if not isinstance(model, dict) or not all(isinstance(model.get(k), (int, float)) for k in ("stature", "width")):
        return None
    stature, width = float(model["stature"]), float(model["width"])
    if not (math.isfinite(stature) and math.isfinite(width) and stature > 0 and width > 0):
        raise InvalidInputError(f"{path}: the model's stature and width must be positive numbers")
    return stature, width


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
