"""The joint-angle curves as a picture, like the paper's Fig. 15–16: ``angles.png``.

Five panels (hip, knee, ankle, shoulder, elbow) against time, the subject's left side in
:data:`LEFT_COLOUR` and right in :data:`RIGHT_COLOUR`, gaps where no person is seen, and each
walking pass shaded and labelled with its motion and facing. Frames where the silhouette is cut
by the image's border (the person entering or leaving) are drawn faint and dotted, and the
panels' scales are set by the other frames, as the model is then fitted to part of a body. Drawn with matplotlib's Agg
canvas (no display, no pyplot state); matplotlib is imported only when a plot is drawn.
"""

from __future__ import annotations

import contextlib
import importlib
import os
import sys
import threading
from collections.abc import Sequence

import numpy as np

from gaitrs._atomic import atomic_path
from gaitrs.passes import WalkingPass
from gaitrs.results import FrameRecord

__all__ = ["JOINTS", "LEFT_COLOUR", "RIGHT_COLOUR", "plot_angles", "preload"]

JOINTS = ("hip", "knee", "ankle", "shoulder", "elbow")
"""The panels, top to bottom."""

LEFT_COLOUR = "#d62728"
"""The left side's curves (red, as gait laboratories draw it)."""

RIGHT_COLOUR = "#1f77b4"
"""The right side's curves (blue)."""

MAX_RUNS = 250
"""A curve of more than four times this many frames is drawn from its first, lowest, highest and
last point (and first gap) in each of this many equal runs of frames, each under 4 of the
panels' 900 pixel columns: the same picture, at a cost that stops growing with the video
(drawn whole, 20,000 frames took 22 MB more memory than 1,000). Shorter curves are drawn whole."""

_ARROWS = {1: "→", -1: "←", 0: "·"}


def preload() -> None:
    """Import what :func:`plot_angles` needs (matplotlib's figure and Agg canvas, PIL's PNG
    writer) in a background thread, unless done: a third of a second in a fresh process, which
    :func:`gaitrs.track_video` spends while the tracker fits the body model (in Rust, without
    the GIL), not after the tracking. :func:`plot_angles` imports them anyway: an import still
    running makes it wait, one that failed is tried again there and raises there."""
    if _PRELOADED.issubset(sys.modules):
        return
    threading.Thread(target=_import_plotting, name="gaitrs-preload", daemon=True).start()


_PRELOADED = frozenset({"matplotlib.figure", "matplotlib.backends.backend_agg", "PIL.PngImagePlugin"})


def _import_plotting() -> None:
    with contextlib.suppress(Exception):
        for module in sorted(_PRELOADED):
            importlib.import_module(module)


def _series(records: Sequence[FrameRecord], name: str, partial: bool) -> np.ndarray:
    """One angle per frame for plotting, NaN (a gap in the line) where there is no pose or the
    frame's ``partial`` flag differs."""
    return np.fromiter((getattr(r.pose, name) if r.pose is not None and r.partial == partial else np.nan
                        for r in records), float, len(records))


def _reduced(values: np.ndarray, runs: int = MAX_RUNS) -> np.ndarray:
    """The positions of ``values`` to draw (see :data:`MAX_RUNS`), in order; NaN is a gap."""
    count = len(values)
    if count <= 4 * runs:
        return np.arange(count)
    width = -(-count // runs)
    grid = np.full(runs * width, np.nan)
    grid[:count] = values
    grid = grid.reshape(runs, width)
    valid = ~np.isnan(grid)
    picks = [valid.argmax(axis=1), width - 1 - valid[:, ::-1].argmax(axis=1),
             np.where(valid, grid, np.inf).argmin(axis=1), np.where(valid, grid, -np.inf).argmax(axis=1)]
    posed, gaps = valid.any(axis=1), (~valid).any(axis=1)
    chosen = [np.flatnonzero(posed) * width + pick[posed] for pick in picks]
    chosen.append(np.flatnonzero(gaps) * width + (~valid).argmax(axis=1)[gaps])
    positions = np.unique(np.concatenate(chosen))
    return positions[positions < count]


def _limits(records: Sequence[FrameRecord], joint: str) -> tuple[float, float] | None:
    """A panel's y range: the whole-silhouette frames' angles, 10° beyond either way."""
    values = [getattr(r.pose, f"{joint}_{side}") for r in records if r.pose is not None and not r.partial
              for side in ("l", "r")]
    return (min(values) - 10, max(values) + 10) if values else None


def plot_angles(path: str | os.PathLike[str], records: Sequence[FrameRecord], passes: Sequence[WalkingPass],
                fps: float, title: str) -> None:
    """Draw the curves of ``records`` to the PNG ``path`` (whole or not at all)."""
    from matplotlib.figure import Figure

    times = np.fromiter((r.time_s for r in records), float, len(records))
    figure = Figure(figsize=(10, 11), dpi=100)
    figure.subplots_adjust(left=0.08, right=0.98, bottom=0.05, top=0.93, hspace=0.12)
    axes = figure.subplots(len(JOINTS), 1, sharex=True)
    for ax, joint in zip(axes, JOINTS):
        for shade, alternate in (("0.93", passes[0::2]), ("0.86", passes[1::2])):  # one shape each, not one a pass
            ax.broken_barh([(walk.first / fps, (walk.last - walk.first) / fps) for walk in alternate], (0, 1),
                           transform=ax.get_xaxis_transform(), color=shade, lw=0)
        for side, colour, label in (("l", LEFT_COLOUR, "left"), ("r", RIGHT_COLOUR, "right")):
            whole, cut = (_series(records, f"{joint}_{side}", partial) for partial in (False, True))
            ax.plot(times[kept := _reduced(whole)], whole[kept], color=colour, lw=1.2, label=label)
            ax.plot(times[kept := _reduced(cut)], cut[kept], color=colour, lw=0.8, ls=":", alpha=0.5)
        if (limits := _limits(records, joint)) is not None:
            ax.set_ylim(*limits)
        ax.axhline(0, color="0.5", lw=0.6)
        ax.set_ylabel(f"{joint} (°)")
        ax.grid(alpha=0.3)
    for number, walk in enumerate(passes, start=1):
        label = f"{number}: moving {_ARROWS[walk.motion]} facing {_ARROWS[walk.facing]}"
        axes[0].annotate(label, (walk.first / fps, 1.02), xycoords=("data", "axes fraction"), va="bottom", fontsize=7)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    figure.suptitle(title)
    with atomic_path(path) as temporary:
        figure.savefig(temporary, format="png", pil_kwargs={"compress_level": 1})  # 20 ms less, 8 % larger
