"""The joint-angle curves as a picture, like the paper's Fig. 15–16: ``angles.png``.

Five panels (hip, knee, ankle, shoulder, elbow) against time, the subject's left side in
:data:`LEFT_COLOUR` and right in :data:`RIGHT_COLOUR`, gaps where no person is seen, and each
walking pass shaded and labelled with its motion and facing. Frames where the walker is not
seen whole (:attr:`gaitrs.results.FrameRecord.seen_whole`: her silhouette cut by the image's
border as she enters or leaves, or the frame marked ``uncertain``) are drawn faint and dotted,
and the panels' scales are set by the other frames, as the model is then fitted to part of a
body. The
curves are gathered a record at a time (:class:`AngleCurves`) into points whose number stops
growing with the video. Drawn with matplotlib's Agg canvas (no display, no pyplot state) on a
figure each process keeps between videos (:class:`AnglePlot`), encoded by OpenCV; matplotlib is
imported only when a plot is drawn or prepared (:func:`preload`).
"""

from __future__ import annotations

import contextlib
import os
import queue
import threading
from collections.abc import Sequence

import cv2
import numpy as np

from gaitrs._atomic import atomic_path
from gaitrs.passes import WalkingPass
from gaitrs.results import FrameRecord

__all__ = ["CHUNK", "DRAWN_WHOLE", "JOINTS", "LEFT_COLOUR", "MARGIN", "MAX_RUNS", "PNG_PARAMETERS", "RIGHT_COLOUR",
           "AngleCurves", "AnglePlot", "Curve", "plot_angles", "preload", "run_width"]

JOINTS = ("hip", "knee", "ankle", "shoulder", "elbow")
"""The panels, top to bottom."""

LEFT_COLOUR = "#d62728"
"""The left side's curves (red, as gait laboratories draw it)."""

RIGHT_COLOUR = "#1f77b4"
"""The right side's curves (blue)."""

DRAWN_WHOLE = 1000
"""A curve of up to this many frames is drawn whole."""

MAX_RUNS = 500
"""A longer curve is drawn from the first, lowest, highest and last point, and the first gap, in
each of at most this many runs of frames (their width a power of two, :func:`run_width`), each
under 2 of the panels' 900 pixel columns: the same picture, from points whose number, and the
memory they take, stop growing with the video (:class:`Curve`; drawn whole, 20,000 frames took
22 MB more memory than 1,000)."""

CHUNK = 1000
"""Frames that :class:`AngleCurves` gathers before it reduces its curves."""

LABEL_SPACING = 0.16
"""A pass is labelled (its number, motion and facing) only if it begins this fraction of the
time axis or more after the last pass labelled: a label is about an eighth of the axis wide, and
the labels of a long video's hundreds of passes would pile up (and took 6 MB more memory for
345 passes than for 17). Every pass is shaded; ``summary.json`` lists them all."""

MARGIN = 10.0
"""Degrees a panel's scale reaches beyond the angles drawn; without a pose in the video, its
scale is this either side of 0, and the time axis the records' own."""

GRID_COLOUR = "#b0b0b0"
"""The grid lines' colour (matplotlib's default)."""

PNG_PARAMETERS = (cv2.IMWRITE_PNG_COMPRESSION, 1, cv2.IMWRITE_PNG_FILTER, cv2.IMWRITE_PNG_FILTER_UP,
                  cv2.IMWRITE_PNG_STRATEGY, cv2.IMWRITE_PNG_STRATEGY_RLE)
"""angles.png's encoding: each row as its difference from the one above, runs of bytes coded
(zlib's RLE strategy). A plot is mostly flat colour: 13 ms and 320 KB, against 38 ms and 360 KB
through matplotlib's savefig (PIL, compression level 1, adaptive filters)."""

_ARROWS = {1: "→", -1: "←", 0: "·"}


def preload() -> None:
    """Import matplotlib's figure and Agg canvas and make the process's :class:`AnglePlot` in a
    background thread, unless one is free or being made: a third of a second in a fresh
    process, which :func:`gaitrs.track_video` spends while the tracker runs (in Rust, without
    the GIL), not after the tracking. :func:`plot_angles` waits for the thread; where it
    failed, the plot makes its figure itself and raises there."""
    if not _free.empty() or _making.locked():
        return
    threading.Thread(target=_prepare, name="gaitrs-preload", daemon=True).start()


def _prepare() -> None:
    with _making, contextlib.suppress(Exception):
        if _free.empty():
            _free.put(AnglePlot())


def run_width(count: int) -> int:
    """The width of the runs a curve of ``count`` frames is drawn from: 1 (drawn whole) up to
    :data:`DRAWN_WHOLE` frames, else the least power of two making at most :data:`MAX_RUNS`."""
    if count <= DRAWN_WHOLE:
        return 1
    width = 2
    while -(-count // width) > MAX_RUNS:
        width *= 2
    return width


def _firsts(keys: np.ndarray) -> np.ndarray:
    """The positions in sorted ``keys`` where each key's stretch begins."""
    return np.flatnonzero(np.r_[True, keys[1:] != keys[:-1]]) if keys.size else keys


def _lasts(keys: np.ndarray) -> np.ndarray:
    """The positions in sorted ``keys`` where each key's stretch ends."""
    return np.flatnonzero(np.r_[keys[1:] != keys[:-1], True]) if keys.size else keys


def _reduced(positions: np.ndarray, values: np.ndarray, width: int) -> np.ndarray:
    """Which of the points (frame ``positions``, increasing; ``values``, NaN a gap) to draw
    when the runs are ``width`` frames wide: in each run the first, last, lowest and highest
    value and the first gap. Reducing what a narrower width (a divisor) kept gives the same."""
    if width == 1:
        return np.arange(len(positions))
    runs = positions // width
    valid = ~np.isnan(values)
    gaps, posed = np.flatnonzero(~valid), np.flatnonzero(valid)
    by_value = posed[np.lexsort((values[posed], runs[posed]))]
    chosen = [gaps[_firsts(runs[gaps])], posed[_firsts(runs[posed])], posed[_lasts(runs[posed])],
              by_value[_firsts(runs[by_value])], by_value[_lasts(runs[by_value])]]
    return np.unique(np.concatenate(chosen))


class Curve:
    """One curve's points to draw, given a chunk of frames at a time (:meth:`extend`) and
    reduced as it grows to those of :func:`run_width` for the frames so far: at most
    5 × :data:`MAX_RUNS` (or :data:`DRAWN_WHOLE`) points, whatever the video's length."""

    def __init__(self) -> None:
        self.count = 0
        self.times = self.values = np.empty(0)
        self._positions = np.empty(0, np.int64)

    def extend(self, times: np.ndarray, values: np.ndarray) -> None:
        """Append the next frames' times and values (NaN: a gap)."""
        positions = np.concatenate((self._positions, np.arange(self.count, self.count + len(values))))
        self.count += len(values)
        times, values = np.concatenate((self.times, times)), np.concatenate((self.values, values))
        kept = _reduced(positions, values, run_width(self.count))
        self._positions, self.times, self.values = positions[kept], times[kept], values[kept]


class AngleCurves:
    """The curves of ``angles.png`` gathered a record at a time (:meth:`add`): per angle, the
    frames where the walker is seen whole and the others (drawn faint) as two :class:`Curve`, and
    per joint the range of the first, which sets its panel's scale.

    Attributes:
        start, duration: the first record's time and the time since, seconds.
        posed: whether any record had a pose.
        curves: the :class:`Curve` of each (angle, cut by the border).
    """

    def __init__(self) -> None:
        self.start: float | None = None
        self.duration = 0.0
        self.posed = False
        self.curves = {(name, partial): Curve() for name in _ANGLES for partial in (False, True)}
        self._low, self._high = np.full(len(_ANGLES), np.inf), np.full(len(_ANGLES), -np.inf)
        self._pending: list[tuple[float, ...]] = []

    def add(self, record: FrameRecord) -> None:
        """Take the next frame's record."""
        self.start = record.time_s if self.start is None else self.start
        self.duration = record.time_s - self.start
        self.posed |= record.pose is not None
        angles = (getattr(record.pose, name) for name in _ANGLES) if record.pose is not None else ()
        self._pending.append((record.time_s, float(not record.seen_whole), *angles))
        if len(self._pending) == CHUNK:
            self.flush()

    def flush(self) -> None:
        """Reduce the curves with the records taken since the last flush."""
        if not self._pending:
            return
        width = 2 + len(_ANGLES)
        rows = np.array([row + (np.nan,) * (width - len(row)) for row in self._pending])
        self._pending = []
        whole = rows[:, 1] == 0
        for column, name in enumerate(_ANGLES, start=2):
            for partial, selected in ((False, whole), (True, ~whole)):
                self.curves[name, partial].extend(rows[:, 0], np.where(selected, rows[:, column], np.nan))
        seen = rows[whole & ~np.isnan(rows[:, 2]), 2:]
        if len(seen):
            self._low, self._high = np.minimum(self._low, seen.min(axis=0)), np.maximum(self._high, seen.max(axis=0))

    def limits(self, joint: str) -> tuple[float, float] | None:
        """A panel's y range: the whole-silhouette frames' angles, :data:`MARGIN` beyond either way."""
        sides = [_ANGLES.index(f"{joint}_{side}") for side in ("l", "r")]
        low, high = self._low[sides].min(), self._high[sides].max()
        return (float(low) - MARGIN, float(high) + MARGIN) if np.isfinite(low) else None


_ANGLES = tuple(f"{joint}_{side}" for joint in JOINTS for side in ("l", "r"))


class AnglePlot:
    """angles.png's figure before its curves are known: the five panels with their labels, grid,
    legend and (empty) lines. :meth:`draw` puts a video's curves and passes in, writes the PNG
    and takes them out again, so that one figure draws video after video (:func:`plot_angles`
    keeps one per process): matplotlib makes a figure's axes, and each panel's ticks when first
    drawn, in about half of the time a plot takes, and the same picture comes out of a figure
    new or reused."""

    def __init__(self) -> None:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
        from matplotlib.ticker import NullLocator

        self.figure = Figure(figsize=(10, 11), dpi=100)
        self.canvas = FigureCanvasAgg(self.figure)
        self.figure.subplots_adjust(left=0.08, right=0.98, bottom=0.05, top=0.93, hspace=0.12)
        self.axes = self.figure.subplots(len(JOINTS), 1)
        self.lines = {}
        for ax, joint in zip(self.axes, JOINTS):
            for side, colour, label in (("l", LEFT_COLOUR, "left"), ("r", RIGHT_COLOUR, "right")):
                (self.lines[f"{joint}_{side}", False],) = ax.plot([], [], color=colour, lw=1.2, label=label)
                (self.lines[f"{joint}_{side}", True],) = ax.plot([], [], color=colour, lw=0.8, ls=":", alpha=0.5)
            ax.axhline(0, color="0.5", lw=0.6)
            ax.set_ylabel(f"{joint} (°)")
            ax.grid(alpha=0.3, axis="y")
        # The upper panels get no time ticks of their own (under matplotlib's shared axis each
        # still makes its own, a third of the drawing's time): _fill draws their grid lines at
        # the bottom panel's.
        for ax in self.axes[:-1]:
            ax.xaxis.set_major_locator(NullLocator())
        self.axes[-1].grid(alpha=0.3, axis="x")
        self.axes[0].legend(loc="upper right", fontsize=8)
        self.axes[-1].set_xlabel("time (s)")
        self.title = self.figure.suptitle("")

    def draw(self, path: str | os.PathLike[str], curves: AngleCurves, passes: Sequence[WalkingPass], fps: float,
             title: str) -> None:
        """Draw ``curves`` (every record added) and ``passes`` of a video at ``fps`` frames per
        second, titled ``title``, to the PNG ``path`` (whole or not at all)."""
        curves.flush()
        added: list = []
        try:
            self._fill(curves, passes, fps, added)
            self.title.set_text(title)
            self.canvas.draw()
            image = cv2.cvtColor(np.asarray(self.canvas.buffer_rgba()), cv2.COLOR_RGBA2BGR)
            encoded = cv2.imencode(".png", image, PNG_PARAMETERS)[1]
            with atomic_path(path) as temporary:
                temporary.write_bytes(encoded.tobytes())
        finally:
            for artist in added:
                artist.remove()

    def _fill(self, curves: AngleCurves, passes: Sequence[WalkingPass], fps: float, added: list) -> None:
        """Put the curves and passes in, each artist made into ``added``; the panels scaled."""
        for (name, partial), line in self.lines.items():
            curve = curves.curves[name, partial]
            line.set_data(curve.times, curve.values)
        start = curves.start if curves.start is not None else 0.0
        for ax, joint in zip(self.axes, JOINTS):
            ax.relim()
            ax.autoscale()  # on again: the last video's ranges were set
            if not curves.posed:  # no curve to scale by
                ax.set_xlim(start, start + max(curves.duration, 1 / fps))
                ax.set_ylim(-MARGIN, MARGIN)
            for shade, alternate in (("0.93", passes[0::2]), ("0.86", passes[1::2])):  # one shape each, not one a pass
                added.append(ax.broken_barh([(walk.first / fps, (walk.last - walk.first) / fps) for walk in alternate],
                                            (0, 1), transform=ax.get_xaxis_transform(), color=shade, lw=0))
            if (limits := curves.limits(joint)) is not None:
                ax.set_ylim(*limits)
        bottom = self.axes[-1]
        low, high = min(ax.get_xlim()[0] for ax in self.axes), max(ax.get_xlim()[1] for ax in self.axes)
        bottom.set_xlim(low, high)
        times = [t for t in bottom.get_xticks() if low <= t <= high]
        for ax in self.axes[:-1]:
            ax.set_xlim(low, high)
            added.append(ax.vlines(times, 0, 1, transform=ax.get_xaxis_transform(), colors=GRID_COLOUR, lw=0.8,
                                   alpha=0.3))
        labelled = -np.inf
        for number, walk in enumerate(passes, start=1):
            if walk.first / fps < labelled + LABEL_SPACING * curves.duration:
                continue
            labelled = walk.first / fps
            label = f"{number}: moving {_ARROWS[walk.motion]} facing {_ARROWS[walk.facing]}"
            added.append(self.axes[0].annotate(label, (labelled, 1.02), xycoords=("data", "axes fraction"),
                                               va="bottom", fontsize=7))


def plot_angles(path: str | os.PathLike[str], curves: AngleCurves, passes: Sequence[WalkingPass], fps: float,
                title: str) -> None:
    """Draw ``curves`` (every record added) to the PNG ``path`` (whole or not at all), with a
    free :class:`AnglePlot` of the process's (made by :func:`preload` or an earlier plot; a new
    one when none is free), given back when it has drawn (one that failed is dropped)."""
    plot = _take()
    plot.draw(path, curves, passes, fps, title)
    _free.put(plot)


_free: queue.SimpleQueue[AnglePlot] = queue.SimpleQueue()
"""The process's figures not drawing: the one :func:`preload` made, then those plots gave back
(one, unless plots were drawn in several threads at once)."""

_making = threading.Lock()
"""Held by :func:`preload`'s thread while it makes a figure."""


def _take() -> AnglePlot:
    """A free figure: the one :func:`preload`'s thread is making (waited for), another free one,
    or a new one."""
    with _making:
        pass
    try:
        return _free.get_nowait()
    except queue.Empty:
        return AnglePlot()
