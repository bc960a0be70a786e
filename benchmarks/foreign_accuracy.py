"""Accuracy on walkers the tracker did not draw (not a test): the foreign-body world.

Renders ``--walks`` sequences of :mod:`gaitrs.foreign` (bodies of their own proportions and
clothes, drawn as polygons, never by the tracker's cones; real motion capture and varied gait
cycles; shadow, texture, noise, MJPG), once, into ``--dir``, and scores on them, by the same
code (:func:`gaitrs.accuracy.joint_errors`), each of:

- ``masks``: :meth:`gaitrs.Tracker.track` on the true masks and the Sobel edges of the masked
  frame (:func:`gaitrs.edges.edge_map`), the body model fitted (never the true one given);
- ``video``: ``gaitrs track`` on the videos (:func:`gaitrs.track_video`, every default);
- ``mediapipe``: MediaPipe Pose 0.10.21 (``benchmarks/peer``, its own virtual environment,
  made on first use), on the same videos, the facing given.

Per joint group, near and far side apart: the mean absolute error and its 95th percentile;
the share of frames with the legs (and arms) the wrong way round, and the errors with them put
right (an oracle: it separates a limb's fit from its identity); the pelvis; coverage (frames
with a pose among those showing the whole walker); frames per second (tracking alone for
``masks``, the whole process for ``video``, MediaPipe's inference alone for the peer).

    python benchmarks/foreign_accuracy.py [--walks 24] [--first-seed 0] [--dir DIR] [--modes masks,video,mediapipe]
                                          [--set NAME=VALUE …] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
from pathlib import Path

import numpy as np

import gaitrs
import gaitrs.identity
from gaitrs import foreign
from gaitrs.accuracy import JointErrors, joint_errors
from gaitrs.edges import edge_map
from gaitrs.pipeline import TrackOptions, track_video
from gaitrs.posecsv import PoseRow, read_pose_csv

sys.path.insert(0, str(Path(__file__).parent / "peer"))
from track_accuracy import config_from  # noqa: E402

GROUPS = {"legs": ("hip", "knee", "ankle"), "arms": ("shoulder", "elbow")}
JOINTS = ("hip", "knee", "ankle", "shoulder", "elbow")


def walks(first: int, count: int, root: Path) -> list[tuple[foreign.ForeignWalk, Path]]:
    """The walks of seeds ``first … first + count − 1``, each written under ``root`` once (again
    where the files there were drawn by another version of the renderer)."""
    out = []
    for seed in range(first, first + count):
        walk = foreign.ForeignWalk.random(seed)
        folder = root / f"walk_{seed:04d}"
        if not _rendered_now(folder / "walk.json"):
            foreign.write(folder, walk)
        out.append((walk, folder))
    return out


def _rendered_now(description: Path) -> bool:
    """Whether the walk described by ``description`` was drawn by this renderer."""
    try:
        return json.loads(description.read_text()).get("renderer") == foreign.RENDERER
    except (OSError, ValueError):
        return False


def linked(video: Path, name: Path) -> Path:
    """``video`` under the file name ``name`` (a copy): the peer names its outputs by the
    video's stem, and every walk's video is ``walk.avi``; copied again where the walk was
    rendered anew since."""
    name.parent.mkdir(parents=True, exist_ok=True)
    if not name.exists() or name.stat().st_mtime < video.stat().st_mtime:
        shutil.copyfile(video, name)
    return name


def track_masks(walk: foreign.ForeignWalk, config: gaitrs.TrackConfig, lag: int) -> tuple[list[PoseRow], float]:
    """The walk tracked on its true masks and the edges of the masked frames; its rows and the
    tracking's seconds."""
    shots = list(foreign.render(walk))
    observations = [(shot.mask, edge_map(shot.mask, shot.image)) for shot in shots]
    tracker = gaitrs.Tracker(config=config)  # its camera its own (gaitrs.horizon), as gaitrs track's
    began = time.perf_counter()
    tracked = list(tracker.track(observations, lag=lag, fps=walk.fps))
    seconds = time.perf_counter() - began
    rows = [PoseRow(t.index, shot.time_s, t.pose, t.score, t.status) for t, shot in zip(tracked, shots)]
    return rows, seconds


def track_videos(folder: Path, out: Path, config: gaitrs.TrackConfig | None) -> tuple[list[PoseRow], float]:
    """``gaitrs track`` of the walk's video; its rows and the whole run's seconds."""
    began = time.perf_counter()
    track_video(folder / "walk.avi", out, TrackOptions(overlay=False, plot=False, progress=False, config=config))
    return read_pose_csv(out / "pose.csv"), time.perf_counter() - began


def scored(rows: list[PoseRow], truth: list[PoseRow], facing: int) -> JointErrors:
    """:func:`joint_errors`, or for a method that found no pose in any frame showing the whole
    walker, no frame compared of those (coverage 0)."""
    try:
        return joint_errors(rows, truth, facing)
    except gaitrs.InvalidInputError:
        visible = sum(row.status == "visible" for row in truth)
        empty, none = {joint: np.zeros(0) for joint in JOINTS}, np.zeros(0, bool)
        return JointErrors(0, visible, empty, empty, np.zeros(0), none, none, empty, empty)


def pooled(scores: list[JointErrors]) -> dict:
    """The scores of several walks as one: every frame counts once."""
    def cat(get) -> np.ndarray:
        return np.concatenate([get(s) for s in scores])

    summary: dict = {"frames": int(sum(s.frames for s in scores)), "visible": int(sum(s.visible for s in scores))}
    for side in ("near", "far"):
        for joint in JOINTS:
            values = cat(lambda s: getattr(s, side)[joint])
            right = cat(lambda s: getattr(s, f"{side}_put_right")[joint])
            summary[f"{side}_{joint}"] = (float(values.mean()), float(np.percentile(values, 95)), float(right.mean()))
        for group, joints in GROUPS.items():
            values = np.concatenate([cat(lambda s: getattr(s, side)[j]) for j in joints])
            summary[f"{side}_{group}"] = (float(values.mean()), float(np.percentile(values, 95)))
    summary["pelvis"] = float(cat(lambda s: s.pelvis).mean())
    summary["legs_swapped"] = float(cat(lambda s: s.legs_swapped).mean())
    summary["arms_swapped"] = float(cat(lambda s: s.arms_swapped).mean())
    summary["coverage"] = summary["frames"] / summary["visible"]
    return summary


def report(name: str, summary: dict, fps: float) -> str:
    """One method's figures as text."""
    lines = [f"\n## {name}: {summary['frames']} frames compared of {summary['visible']} showing the whole walker "
             f"(coverage {summary['coverage']:.1%}), {fps:.0f} frames/s",
             f"{'joint':10}{'near':>8}{'p95':>7}{'right':>8}{'far':>8}{'p95':>7}{'right':>8}"]
    for joint in JOINTS:
        near, far = summary[f"near_{joint}"], summary[f"far_{joint}"]
        lines.append(f"{joint:10}{near[0]:7.1f}°{near[1]:6.1f}°{near[2]:7.1f}°{far[0]:7.1f}°{far[1]:6.1f}°{far[2]:7.1f}°")
    for group in GROUPS:
        near, far = summary[f"near_{group}"], summary[f"far_{group}"]
        lines.append(f"{group:10}{near[0]:7.1f}°{near[1]:6.1f}°{'':8}{far[0]:7.1f}°{far[1]:6.1f}°")
    lines.append(f"pelvis    {summary['pelvis']:7.2f} px;  legs the wrong way round {summary['legs_swapped']:.1%}, "
                 f"arms {summary['arms_swapped']:.1%} of the frames")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--walks", type=int, default=24)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--dir", type=Path, default=Path.home() / ".cache" / "gaitrs" / "foreign")
    parser.add_argument("--modes", default="masks,video,mediapipe")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("--lag", type=int, default=gaitrs.identity.LAG,
                        help="masks: frames behind which the limbs' labelling is decided (0: as fitted)")
    parser.add_argument("--json", type=Path, help="write every method's figures here")
    arguments = parser.parse_args()
    config = config_from(arguments.set)
    chosen = list(zip(*walks(arguments.first_seed, arguments.walks, arguments.dir / "walks")))
    truths = [read_pose_csv(folder / "truth.csv") for folder in chosen[1]]
    modes = arguments.modes.split(",")
    results = {}
    for mode in modes:
        scores, seconds, frames = [], 0.0, 0
        if mode == "mediapipe":
            from mediapipe_peer import ensure_venv, run_mediapipe

            out = arguments.dir / "mediapipe"
            videos = [(linked(folder / "walk.avi", out / "videos" / f"{folder.name}.avi"), walk.facing)
                      for walk, folder in zip(*chosen)]
            csvs = run_mediapipe(videos, out, ensure_venv())
            for (walk, folder), truth, (video, _) in zip(zip(*chosen), truths, videos):
                csv = csvs[video]
                scores.append(scored(read_pose_csv(csv), truth, walk.facing))
                peer = json.loads((csv.parent / "peer.json").read_text())
                seconds += peer["inference_s"]
                frames += peer["frames"]
        else:
            for (walk, folder), truth in zip(zip(*chosen), truths):
                if mode == "masks":
                    rows, took = track_masks(walk, config, arguments.lag)
                else:
                    rows, took = track_videos(folder, arguments.dir / "video" / folder.name, config if arguments.set else None)
                scores.append(scored(rows, truth, walk.facing))
                seconds += took
                frames += len(rows)
                last = scores[-1]
                print(f"{mode} {folder.name} {walk.motion:26} {walk.facing:+d} {walk.stature:5.0f} px: "
                      f"legs {np.mean([last.near[j].mean() for j in GROUPS['legs']]):5.1f}° / "
                      f"{np.mean([last.far[j].mean() for j in GROUPS['legs']]):5.1f}°, swapped {last.legs_swapped.mean():4.0%}, "
                      f"arms {last.arms_swapped.mean():4.0%}, pelvis {last.pelvis.mean():5.1f} px", flush=True)
        results[mode] = pooled(scores) | {"fps": frames / seconds}
        print(report(mode, results[mode], results[mode]["fps"]), flush=True)
    if arguments.json is not None:
        arguments.json.write_text(json.dumps(results, indent=1) + "\n")


if __name__ == "__main__":
    main()
