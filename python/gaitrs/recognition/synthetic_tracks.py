"""Track folders made from rendered sequences, two ways.

``observe="truth"``: each frame of :func:`gaitrs.synth.render_sequence` is observed by its true
silhouette and the edges of the masked frame (:func:`gaitrs.edges.edge_map`) and tracked by
:class:`gaitrs.Tracker`, which fits the body model itself; the folder gets ``pose.csv`` and a
``summary.json`` whose ``"body_model"`` holds the fitted stature and width, the layout
:mod:`.tracks` reads. ``observe="video"``: the sequence is written as a video
(:func:`gaitrs.synth.write_sequence`) and tracked by ``gaitrs track``
(:func:`gaitrs.pipeline.track_video`: background, segmentation, shadows, tracking), which writes
the folder. Either way ``truth.json`` beside them gives the walker's true stature, width,
cadence and stride.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

from gaitrs import synth
from gaitrs._atomic import atomic_path
from gaitrs.edges import edge_map
from gaitrs.errors import InvalidInputError
from gaitrs.pipeline import TrackOptions, track_video
from gaitrs.posecsv import PoseRow, write_pose_csv
from gaitrs.recognition.tracks import POSE_FILE, SUMMARY_FILE
from gaitrs.tracking import Tracker

__all__ = ["OBSERVATIONS", "TRUTH_FILE", "track_synthetic"]

OBSERVATIONS = ("truth", "video")
TRUTH_FILE = "truth.json"


def _write_json(path: Path, content: dict) -> None:
    with atomic_path(path) as temporary:
        temporary.write_text(json.dumps(content, indent=2) + "\n", "utf-8")


def _track_truth(out: Path, walker: synth.Walker, scene: synth.Scene, frames: int | None) -> None:
    """Track the true silhouettes and their edges into ``out``."""
    shots = list(synth.render_sequence(walker, scene, frames))
    tracker = Tracker(camera=scene.camera())
    results = tracker.track((shot.mask, edge_map(shot.mask, shot.image)) for shot in shots)
    rows = [PoseRow(r.index, shots[r.index].time_s, r.pose, r.score, r.status) for r in results]
    out.mkdir(parents=True, exist_ok=True)
    write_pose_csv(out / POSE_FILE, rows)
    model = tracker.model
    _write_json(out / SUMMARY_FILE, {
        "generator": "gaitrs.recognition.synthetic_tracks (true silhouettes, edge_map edges)",
        "frames": len(rows),
        "body_model": {"stature": model.stature, "width": model.width} if model is not None else None,
    })


def _track_video(out: Path, walker: synth.Walker, scene: synth.Scene, frames: int | None) -> None:
    """Write the sequence as a video and track it with ``gaitrs track`` into ``out``."""
    with tempfile.TemporaryDirectory(prefix="gaitrs-synthetic-") as folder:
        files = synth.write_sequence(folder, walker, scene, frames)
        track_video(files.video, out, TrackOptions(progress=False))


def track_synthetic(
    out_dir: str | os.PathLike[str],
    walker: synth.Walker,
    scene: synth.Scene,
    frames: int | None = None,
    observe: str = "truth",
) -> Path:
    """Render, observe and track one sequence into the track folder ``out_dir``; ``observe`` is
    one of :data:`OBSERVATIONS`."""
    if observe not in OBSERVATIONS:
        raise InvalidInputError(f"observe must be one of {', '.join(OBSERVATIONS)}; got {observe!r}")
    out = Path(out_dir)
    (_track_truth if observe == "truth" else _track_video)(out, walker, scene, frames)
    _write_json(out / TRUTH_FILE, {
        "stature": walker.stature, "width": walker.width, "direction": walker.direction,
        "gait": walker.cycle().name, "phase": walker.phase, "seed": scene.seed,
        "cadence": 120.0 * walker.cycles_per_second(), "stride_px": walker.speed() / walker.cycles_per_second(),
    })
    return out
