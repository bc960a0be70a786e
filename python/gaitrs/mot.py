"""The joint angles as an OpenSim motion file (``.mot``), as gait-analysis tools read them.

The header is OpenSim's (``name``, ``version=1``, ``nRows``, ``nColumns``, ``inDegrees=yes``,
``endheader``), then a tab-separated ``time`` column and one column per angle, named as
OpenSim's gait2392 (and gait2354, gait10dof18musc) models name their coordinates, the arms as
its full-body models do. One row per frame with a pose; frames without one are left out.

Sign conventions (ours are method.md §7):

- ``hip_flexion``: + flexion (thigh forward), as ours. OpenSim measures it from the pelvis, we
  from the vertical with the trunk upright, so OpenSim's includes the pelvis tilt.
- ``knee_angle``: in gait2392/2354 **flexion is negative** (its range is −120°…10°; the shared
  ``gait2354_subject01_walk1_ik.mot`` swings to −70° in swing). Ours is flexion +, so the file
  holds ``−knee``. (The Rajagopal 2015 model's ``knee_angle`` is flexion +; negate the column
  for it.)
- ``ankle_angle``: + dorsiflexion, as ours.
- ``arm_flex``: + flexion (upper arm forward), as our shoulder; ``elbow_flex``: + flexion, as ours.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterable
from pathlib import Path

from gaitrs._atomic import atomic_path
from gaitrs.results import FrameRecord

__all__ = ["MOT_COLUMNS", "MotWriter", "write_mot"]

MOT_COLUMNS: tuple[tuple[str, str, int], ...] = tuple(
    (f"{coordinate}_{side}", f"{joint}_{side}", sign)
    for side in ("r", "l")
    for coordinate, joint, sign in (
        ("hip_flexion", "hip", 1),
        ("knee_angle", "knee", -1),
        ("ankle_angle", "ankle", 1),
        ("arm_flex", "shoulder", 1),
        ("elbow_flex", "elbow", 1),
    )
)
"""(OpenSim column, our joint, sign) of each angle column, in the file's order."""


class MotWriter:
    """Writes the posed records given to :meth:`add`, as they come, to the OpenSim ``.mot`` at
    ``path``, which appears whole at :meth:`close` (or not at all). The header counts the
    rows, so they wait in a temporary file beside ``path`` until then; use it as a context
    manager, which closes it on success and drops it on an error."""

    def __init__(self, path: str | os.PathLike[str], name: str = "gaitrs") -> None:
        self.path, self.name, self.rows = Path(path), name, 0
        self._body = tempfile.TemporaryFile("w+", dir=self.path.parent)

    def add(self, record: FrameRecord) -> None:
        """Append ``record``'s angles, if it has a pose."""
        if record.pose is None:
            return
        angles = (sign * getattr(record.pose, joint) for _, joint, sign in MOT_COLUMNS)
        self._body.write("\t".join((f"{record.time_s:.6f}", *(f"{a + 0.0:.3f}" for a in angles))) + "\n")
        self.rows += 1

    def close(self) -> None:
        """Write the file: the header, then the rows."""
        header = [self.name, "version=1", f"nRows={self.rows}", f"nColumns={len(MOT_COLUMNS) + 1}", "inDegrees=yes",
                  "endheader", "\t".join(("time", *(column for column, _, _ in MOT_COLUMNS)))]
        with self._body, atomic_path(self.path) as temporary, open(temporary, "w") as out:
            out.write("\n".join(header) + "\n")
            self._body.seek(0)
            shutil.copyfileobj(self._body, out)

    def __enter__(self) -> MotWriter:
        return self

    def __exit__(self, kind: type[BaseException] | None, *_: object) -> None:
        if kind is None:
            self.close()
        else:
            self._body.close()


def write_mot(path: str | os.PathLike[str], records: Iterable[FrameRecord], name: str = "gaitrs") -> None:
    """Write the posed ``records`` as an OpenSim ``.mot``; the file appears whole or not at all."""
    with MotWriter(path, name) as mot:
        for record in records:
            mot.add(record)
