"""The contract's ``pose.csv``: one row per video frame (method.md §7).

The header is ``frame,time_s,x,y,hip_l,knee_l,ankle_l,hip_r,knee_r,ankle_r,shoulder_l,elbow_l,
shoulder_r,elbow_r,pef,status``; where no pose is known the pose fields are empty and ``status``
says why. No field is ever NaN.
"""

from __future__ import annotations

import contextlib
import csv
import math
import os
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass

from gaitrs._atomic import atomic_path
from gaitrs._native import JOINT_NAMES, Pose
from gaitrs.errors import InvalidInputError

__all__ = ["POSE_COLUMNS", "PoseRow", "pose_csv_writer", "read_pose_csv", "write_pose_csv"]

POSE_COLUMNS: tuple[str, ...] = ("frame", "time_s", "x", "y", *JOINT_NAMES, "pef", "status")
"""The columns of ``pose.csv``, in order."""


@dataclass(frozen=True)
class PoseRow:
    """One frame of ``pose.csv``: its index from 0, time, pose (or ``None``), PEF and status."""

    frame: int
    time_s: float
    pose: Pose | None
    pef: float | None
    status: str


def _number(value: float | None, digits: int) -> str:
    if value is None:
        return ""
    if not math.isfinite(value):
        raise InvalidInputError(f"refusing to write a non-finite number ({value}) to pose.csv")
    return f"{value:.{digits}f}"


def _fields(row: PoseRow) -> list[str]:
    values = row.pose.to_dict().values() if row.pose is not None else [None] * (2 + len(JOINT_NAMES))
    pose = [_number(v, 3) for v in values]
    return [str(row.frame), _number(row.time_s, 6), *pose, _number(row.pef, 6), row.status]


@contextlib.contextmanager
def pose_csv_writer(path: str | os.PathLike[str]) -> Iterator[Callable[[PoseRow], None]]:
    """Yield a function that writes one row to ``path`` in the contract's columns, as the rows
    come; the file appears whole when the block ends, or not at all if it raises."""
    with atomic_path(path) as temporary, open(temporary, "w", newline="") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(POSE_COLUMNS)
        yield lambda row: writer.writerow(_fields(row))


def write_pose_csv(path: str | os.PathLike[str], rows: Iterable[PoseRow]) -> None:
    """Write ``rows`` to ``path`` in the contract's columns; the file appears whole or not at all."""
    with pose_csv_writer(path) as write:
        for row in rows:
            write(row)


def _optional(text: str) -> float | None:
    return float(text) if text != "" else None


def read_pose_csv(path: str | os.PathLike[str]) -> list[PoseRow]:
    """Read a ``pose.csv`` written by gaitrs (or by anything keeping to the contract)."""
    with open(path, newline="") as source:
        reader = csv.reader(source)
        header = tuple(next(reader, ()))
        if header != POSE_COLUMNS:
            raise InvalidInputError(f"{path}: not a pose.csv; its header is {','.join(header)!r}")
        rows = []
        for fields in reader:
            record = dict(zip(POSE_COLUMNS, fields, strict=True))
            pose = None
            if record["x"] != "":
                pose = Pose(**{name: float(record[name]) for name in ("x", "y", *JOINT_NAMES)})
            rows.append(
                PoseRow(int(record["frame"]), float(record["time_s"]), pose, _optional(record["pef"]), record["status"])
            )
        return rows
