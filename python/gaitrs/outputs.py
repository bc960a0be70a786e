"""What :func:`gaitrs.track_video` makes of each frame's record, as the records come.

``pose.csv`` and ``pose.mot`` are written a row at a time, the walking passes found run by run
(:class:`gaitrs.passes.PassFinder`) and the plot's curves gathered in bounded memory
(:class:`gaitrs.plots.AngleCurves`), with the counts ``summary.json`` reports: nothing is kept
per frame, so the memory a track takes stops growing with the video (the passes hold the run of
frames in view at the time). The files appear in the staging folder whole, when
:meth:`RecordOutputs.finish` has drawn the plot, or not at all.
"""

from __future__ import annotations

import contextlib
from collections import Counter
from pathlib import Path

from gaitrs.mot import MotWriter
from gaitrs.passes import PassFinder, WalkingPass
from gaitrs.plots import AngleCurves, plot_angles
from gaitrs.posecsv import pose_csv_writer
from gaitrs.results import FrameRecord

__all__ = ["RecordOutputs"]


class RecordOutputs(contextlib.ExitStack):
    """Writes ``pose`` (``pose.csv``) and ``mot`` (``pose.mot``, its header naming ``name``)
    from the records given to :meth:`add`, in order, and at :meth:`finish` draws ``angles``
    (``angles.png``) of a video at ``fps`` frames per second titled ``title``. A context
    manager: leaving it on an error removes what it had written.

    Attributes:
        frames: the records taken.
        first, last: the first and last one's frame index.
        statuses: records per status.
        posed: whether any had a pose.
        passes: the walking passes, once :meth:`finish` has run.
    """

    def __init__(self, files: dict[str, Path], name: str, fps: float, title: str) -> None:
        super().__init__()
        self.files, self.fps, self.title = files, fps, title
        self.frames, self.first, self.last, self.posed = 0, None, None, False
        self.statuses: Counter[str] = Counter()
        self.passes: list[WalkingPass] = []
        self._finder: PassFinder | None = None
        self._curves = AngleCurves()
        self._row = self.enter_context(pose_csv_writer(files["pose"]))
        self._mot = self.enter_context(MotWriter(files["mot"], name))

    def add(self, record: FrameRecord, stature: float | None) -> None:
        """Take the next record, of a person ``stature`` input pixels tall (``None`` while the
        body model is not yet known, which it is by the first record with a pose)."""
        if self._finder is None and stature is not None:
            self._finder = PassFinder(self.fps, stature)
        if self._finder is not None:
            self._finder.add(record)
        self._row(record.row())
        self._mot.add(record)
        self._curves.add(record)
        self.frames += 1
        self.first = record.index if self.first is None else self.first
        self.last = record.index
        self.statuses[record.status] += 1
        self.posed |= record.pose is not None

    def finish(self) -> None:
        """After the last record: the passes, the plot, and ``pose.csv`` and ``pose.mot`` closed."""
        self.passes = self._finder.finish() if self._finder is not None else []
        plot_angles(self.files["angles"], self._curves, self.passes, self.fps, self.title)
        self.close()
