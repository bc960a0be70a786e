"""Track folders made from rendered sequences, as ``gaitrs track`` makes them from video.

Each frame of a :func:`gaitrs.synth.render_sequence` is observed by its true silhouette and the
edges of the masked frame (:func:`gaitrs.edges.edge_map`), not by the video pipeline's own
segmentation, and tracked by :class:`gaitrs.Tracker`, which fits the body model itself. The folder
gets ``pose.csv`` and a ``summary.json`` whose ``"model"`` holds the fitted stature and width
(and ``"truth"`` the walker's), the layout :mod:`.tracks` reads.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from gaitrs import synth
from gaitrs._atomic import atomic_path
from gaitrs.edges import edge_map
from gaitrs.posecsv import PoseRow, write_pose_csv
from gaitrs.recognition.tracks import POSE_FILE, SUMMARY_FILE
from gaitrs.tracking import Tracker

__all__ = ["track_synthetic"]


def track_synthetic(
    out_dir: str | os.PathLike[str], walker: synth.Walker, scene: synth.Scene, frames: int | None = None
) -> Path:
    """Render, observe and track one sequence into the track folder ``out_dir``."""
    shots = list(synth.render_sequence(walker, scene, frames))
    tracker = Tracker(camera=scene.camera())
    results = tracker.track((shot.mask, edge_map(shot.mask, shot.image)) for shot in shots)
    rows = [PoseRow(r.index, shots[r.index].time_s, r.pose, r.score, r.status) for r in results]
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    write_pose_csv(out / POSE_FILE, rows)
    model = tracker.model
    summary = {
        "generator": "gaitrs.recognition.synthetic_tracks (true silhouettes, edge_map edges)",
        "frames": len(rows),
        "model": {"stature": model.stature, "width": model.width} if model is not None else None,
        "direction": tracker.direction,
        "truth": {"stature": walker.stature, "width": walker.width, "direction": walker.direction,
                  "gait": walker.cycle().name, "phase": walker.phase, "seed": scene.seed,
                  "cadence": 120.0 * walker.cycles_per_second(),
                  "stride_px": walker.speed() / walker.cycles_per_second()},
    }
    with atomic_path(out / SUMMARY_FILE) as temporary:
        temporary.write_text(json.dumps(summary, indent=2) + "\n", "utf-8")
    return out
