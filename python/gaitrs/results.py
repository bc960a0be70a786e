"""What the pipeline keeps of each frame: its pose in the input's pixels, S, status and facing.

A :class:`FrameRecord` is one row of ``pose.csv`` plus the facing the tracker found from the
image, which ``summary.json`` reports per walking pass and the overlay draws with.
"""

from __future__ import annotations

from dataclasses import dataclass

from gaitrs._native import Pose
from gaitrs.posecsv import PoseRow

__all__ = ["EMPTY_STATUSES", "FrameRecord"]

EMPTY_STATUSES = {
    "no person": "the silhouette is empty: nothing in view differs from the background",
    "too small": "the silhouette is under half the person's stature tall: not a whole person",
    "no view": "the silhouette covers over half the frame: a black or blank frame, a covered or knocked camera, "
               "not a person",
}
"""The statuses of a frame without a pose, and what each means. The tracker's own statuses
(``tracked``, ``initialized``, ``recovered``, ``started``, and ``uncertain`` for a frame where it
could not see the walker whole, or its fit went wrong) come with a pose."""


@dataclass(frozen=True, slots=True)
class FrameRecord:
    """One frame's outcome.

    Attributes:
        index: the frame's index in the input, counting from 0.
        time_s: its time, ``index / fps``.
        pose: the pose in the input's pixels (``None`` without a person).
        pef: its whole-body S.
        status: a tracker status, or a key of :data:`EMPTY_STATUSES`.
        facing: +1 faces image right, -1 image left, ``None`` without a pose.
        partial: the silhouette touches the image's border (the person is partly out of view).
    """

    index: int
    time_s: float
    pose: Pose | None
    pef: float | None
    status: str
    facing: int | None
    partial: bool = False

    @property
    def seen_whole(self) -> bool:
        """Whether the walker was seen whole: her silhouette not cut by the image's border and
        the frame not marked ``uncertain`` (hidden in part, or a fit gone wrong). The walking
        passes' angle ranges and the plot's solid curves are of these frames alone."""
        return not self.partial and self.status != "uncertain"

    def row(self) -> PoseRow:
        """The frame as a row of ``pose.csv``."""
        return PoseRow(self.index, self.time_s, self.pose, self.pef, self.status)
