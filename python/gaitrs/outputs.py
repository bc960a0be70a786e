"""What :func:`gaitrs.track_video` makes of each frame's record, as the records come.

``pose.csv`` and ``pose.mot`` are written a row at a time, the walking passes found run by run
(:class:`gaitrs.passes.PassFinder`) and the plot's curves gathered in bounded memory
(:class:`gaitrs.plots.AngleCurves`), with the counts ``summary.json`` reports, each record's pose
low-pass filtered first (:class:`gaitrs.smoothing.Smoother`, which holds a few seconds of it):
nothing is kept per frame, so the memory a track takes stops growing with the video (the passes
hold the run of frames in view at the time). The files appear in the staging folder whole, when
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
from gaitrs.smoothing import CUTOFF_HZ, Smoother

__all__ = ["RecordOutputs"]


class RecordOutputs(contextlib.ExitStack):
    """Writes ``pose`` (``pose.csv``) and ``mot`` (``pose.mot``, its header naming ``name``)
    from the records given to :meth:`add`, in order, their poses low-pass filtered at
    ``cutoff`` Hz (:class:`gaitrs.smoothing.Smoother`; 0 leaves them as fitted), and at
    :meth:`finish` draws ``angles`` (``angles.png``, if ``files`` has it) of a video at ``fps``
    frames per second titled ``title``. A context manager: leaving it on an error removes what
    it had written.

    Attributes:
        frames: the records taken.
        first, last: the first and last one's frame index.
        statuses: records per status.
        posed: whether any had a pose.
        passes: the walking passes, once :meth:`finish` has run.
        cutoff: the cut-off the poses are filtered at, Hz; ``None`` where they are written as
            fitted (none asked, or one too near half the frame rate).
    """

    def __init__(self, files: dict[str, Path], name: str, fps: float, title: str, cutoff: float = CUTOFF_HZ) -> None:
        super().__init__()
        self._smoother = Smoother(fps, cutoff)
        self.cutoff = cutoff if self._smoother.active else None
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
        for ready in self._smoother.add(record):
            self._write(ready)
        self.frames += 1
        self.first = record.index if self.first is None else self.first
        self.last = record.index
        self.statuses[record.status] += 1
        self.posed |= record.pose is not None

    def _write(self, record: FrameRecord) -> None:
        """One record, filtered, into the files, the passes and the curves."""
        if self._finder is not None:
            self._finder.add(record)
        self._row(record.row())
        self._mot.add(record)
        self._curves.add(record)

    def finish(self) -> None:
        """After the last record: the passes, the plot, and ``pose.csv`` and ``pose.mot`` closed."""
        for ready in self._smoother.finish():
            self._write(ready)
        self.passes = self._finder.finish() if self._finder is not None else []
        if "angles" in self.files:
            plot_angles(self.files["angles"], self._curves, self.passes, self.fps, self.title)
        self.close()
