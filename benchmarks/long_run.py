"""Long runs of a walker who keeps walking (:func:`gaitrs.synth.pacing`: across a 384×288 view
and back, 180 px tall, 25 frames/s, turning round at each side), 20,000 frames by default: memory,
drift of the pelvis estimate against the truth, and identical output for identical input. The
soak (``.ci/soak``) runs it with ``--check``, which exits 1 when a bound below is passed.

1. ``Tracker``: a child process renders the walker's true silhouettes on the fly (edges by
   :func:`gaitrs.edge_map`), streams them through :meth:`gaitrs.Tracker.track` (the body model
   fitted to the first frames) and keeps nothing but, per block of 1,000 frames, its resident
   memory at the block's end (``VmRSS``), the pelvis error's mean and 95th percentile, and the
   statuses; and a digest of every pose, status and S. It runs twice, the second time with
   another hash seed and one thread for OpenMP and OpenCV: the digests must be equal.
2. ``gaitrs track``: the walk rendered (textured scene, blur, sensor noise) and written as mp4,
   tracked by ``gaitrs track`` in a child process whose peak memory is measured as
   ``benchmarks/track_memory.py`` does (the background's, then the rest's), and again on its
   first 1,000 frames; pose.csv's pelvis against the truth, per block as above.
3. ``gaitrs batch``: the video and a cut of its first 2,000 frames in one folder, batched with 1
   and with 2 worker processes: every pose.csv and pose.mot must be byte for byte the same in
   the two, and the long video's the same as ``gaitrs track``'s.

Bounds (``--check``): the Tracker's memory at the end within :data:`MEMORY_GROWTH` MiB of its
memory after the second block; ``gaitrs track``'s peak after the background within
:data:`TRACK_GROWTH` KiB a frame of the 1,000-frame run's; the last block's mean pelvis error
within :func:`drift_bound` of the first's; the outputs identical.

    python benchmarks/long_run.py [--frames 20000] [--only tracker,track,batch] [--check] [--keep DIR]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2
import numpy as np

from gaitrs import synth
from gaitrs.posecsv import read_pose_csv

sys.path.insert(0, str(Path(__file__).resolve().parent))
from track_memory import _TRACK_CHILD, peak_rss  # noqa: E402  (the same measurement of peak memory)

WALKER = synth.Walker(stature=180.0)
SCENE = synth.Scene(seed=3)
BLOCK = 1000
MEMORY_GROWTH = 10.0
"""MiB: see the module doc."""

TRACK_GROWTH = 0.6
"""KiB a frame: ``gaitrs track`` keeps nothing per frame (:mod:`gaitrs.outputs`), but its peak
still grows by 0.34–0.39 KiB a frame (159.6 and 166.8 MiB after the background at 1,000 and
20,000 frames of benchmarks/track_memory.py's video): 2.6 MiB while tracking, OpenCV's mp4
writer indexing every overlay frame until it closes (2.8 MiB for 20,000 frames written alone),
and the rest after it, the 345 walking passes angles.png shades and summary.json lists. A
frame's record kept would pass the bound (0.79 KiB a frame), its image or observation by far."""


def drift_bound(first: float) -> float:
    """The most the last block's mean pelvis error may be, given the first block's."""
    return max(first + 0.5, 1.5 * first)


_TRACKER_CHILD = r"""
import hashlib, itertools, json, sys
import numpy as np
import gaitrs
from gaitrs import synth

frames, block = int(sys.argv[1]), int(sys.argv[2])
walker, scene = synth.Walker(stature=float(sys.argv[3])), synth.Scene(seed=int(sys.argv[4]))
camera, model = scene.camera(), gaitrs.BodyModel(walker.stature, walker.width)
truth = {}

def silhouettes():
    for index, (pose, direction) in enumerate(itertools.islice(synth.pacing(walker, scene), frames)):
        truth[index] = pose
        mask, _ = gaitrs.render(model, pose, camera, direction)
        yield mask, gaitrs.edge_map(mask)

def rss():
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) for line in status if line.startswith("VmRSS:")) / 1024

digest, errors, statuses, blocks = hashlib.sha256(), [], {}, []
for result in gaitrs.Tracker(camera=camera).track(silhouettes()):
    true = truth.pop(result.index)
    fields = result.pose.to_dict() if result.pose is not None else {}
    digest.update(json.dumps([result.index, fields, result.status, result.score]).encode())
    statuses[result.status] = statuses.get(result.status, 0) + 1
    if result.pose is not None:
        errors.append(float(np.hypot(result.pose.x - true.x, result.pose.y - true.y)))
    if (result.index + 1) % block == 0:
        blocks.append({"frames": result.index + 1, "rss_mib": rss(), "pelvis_mean": float(np.mean(errors)),
                       "pelvis_p95": float(np.percentile(errors, 95)), "statuses": statuses})
        errors, statuses = [], {}
print(json.dumps({"digest": digest.hexdigest(), "blocks": blocks}))
"""


def tracker_runs(frames: int) -> list[dict]:
    """The Tracker child run twice, the second time with another hash seed and one thread."""
    runs = []
    for env in ({}, {"PYTHONHASHSEED": "12345", "OMP_NUM_THREADS": "1", "OPENCV_FOR_THREADS_NUM": "1"}):
        start = time.perf_counter()
        result = subprocess.run([sys.executable, "-c", _TRACKER_CHILD, str(frames), str(BLOCK), str(WALKER.stature),
                                 str(SCENE.seed)], capture_output=True, text=True, env=os.environ | env)
        if result.returncode != 0:
            raise SystemExit(f"the Tracker run failed: {result.stderr}")
        runs.append(json.loads(result.stdout) | {"seconds": time.perf_counter() - start})
    return runs


def write_walk(path: Path, frames: int) -> list:
    """The walk's first ``frames`` frames as mp4 at ``path``; the true poses."""
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), SCENE.fps, (SCENE.width, SCENE.height))
    truth = []
    for shot in synth.render_pacing(WALKER, SCENE, frames):
        writer.write(shot.image)
        truth.append(shot.pose)
    writer.release()
    return truth


def blocks_of(pose_csv: Path, truth: list) -> list[dict]:
    """Per block of pose.csv's rows: the pelvis error's mean and 95th percentile, the statuses."""
    rows, blocks = read_pose_csv(pose_csv), []
    for begin in range(0, len(rows) - BLOCK + 1, BLOCK):
        chunk = rows[begin : begin + BLOCK]
        errors = [np.hypot(r.pose.x - truth[r.frame].x, r.pose.y - truth[r.frame].y) for r in chunk if r.pose is not None]
        statuses: dict[str, int] = {}
        for row in chunk:
            statuses[row.status] = statuses.get(row.status, 0) + 1
        blocks.append({"frames": begin + BLOCK, "pelvis_mean": float(np.mean(errors)),
                       "pelvis_p95": float(np.percentile(errors, 95)), "statuses": statuses})
    return blocks


def gaitrs_cli(*arguments: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "gaitrs", *arguments, "--quiet"], capture_output=True, text=True)


def _pelvis(blocks: list[dict]) -> str:
    first, last = blocks[0], blocks[-1]
    return (f"pelvis error, frames 1–{BLOCK}: mean {first['pelvis_mean']:.2f} px (95th percentile "
            f"{first['pelvis_p95']:.2f}); frames {last['frames'] - BLOCK + 1}–{last['frames']}: mean "
            f"{last['pelvis_mean']:.2f} px ({last['pelvis_p95']:.2f})")


def _drifted(blocks: list[dict]) -> bool:
    return blocks[-1]["pelvis_mean"] > drift_bound(blocks[0]["pelvis_mean"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=20000)
    parser.add_argument("--only", default="tracker,track,batch", help="comma-separated: tracker, track, batch")
    parser.add_argument("--check", action="store_true", help="exit 1 when a bound is passed")
    parser.add_argument("--keep", type=Path, default=None, help="keep the video and the outputs in this folder")
    arguments = parser.parse_args()
    parts, frames, failures = arguments.only.split(","), arguments.frames, []
    if frames < 2 * BLOCK:
        raise SystemExit(f"--frames must be at least {2 * BLOCK}")

    if "tracker" in parts:
        first, second = tracker_runs(frames)
        blocks = first["blocks"]
        growth = blocks[-1]["rss_mib"] - blocks[1]["rss_mib"]
        print(f"Tracker, {frames} frames ({first['seconds']:.0f} s and {second['seconds']:.0f} s): resident memory "
              f"{blocks[1]['rss_mib']:.1f} MiB after {blocks[1]['frames']} frames, {blocks[-1]['rss_mib']:.1f} MiB at "
              f"the end ({growth:+.1f}); {_pelvis(blocks)}; digests {'equal' if first['digest'] == second['digest'] else 'DIFFER'}")
        print("  per block: " + ", ".join(f"{b['pelvis_mean']:.2f}" for b in blocks) + " px; statuses "
              + json.dumps({k: sum(b["statuses"].get(k, 0) for b in blocks) for k in blocks[0]["statuses"]}), flush=True)
        failures += ["Tracker memory grew"] * (growth > MEMORY_GROWTH) + ["Tracker pelvis drifted"] * _drifted(blocks)
        failures += ["Tracker output differs between runs"] * (first["digest"] != second["digest"])

    with tempfile.TemporaryDirectory() as temporary:
        root = arguments.keep or Path(temporary)
        walks = root / "walks"
        if "track" in parts or "batch" in parts:
            walks.mkdir(parents=True, exist_ok=True)
            truth = write_walk(walks / "long.mp4", frames)
        if "track" in parts:
            write_walk(root / "first1000.mp4", BLOCK)
            peaks = {}
            for name, video in (("long", walks / "long.mp4"), ("first1000", root / "first1000.mp4")):
                seconds, marks = peak_rss(_TRACK_CHILD, "track", str(video), "-o", str(root / f"track-{name}"), "--quiet")
                peaks[name] = (*marks, seconds)
            blocks = blocks_of(root / "track-long" / "pose.csv", truth)
            (bg_long, rest_long, seconds), (bg_short, rest_short, _) = peaks["long"], peaks["first1000"]
            print(f"gaitrs track, {frames} frames ({seconds:.0f} s): peak memory {max(bg_long, rest_long):.1f} MiB "
                  f"(background {bg_long:.1f}, after it {rest_long:.1f}) against {max(bg_short, rest_short):.1f} "
                  f"({bg_short:.1f}, {rest_short:.1f}) for its first {BLOCK}; {_pelvis(blocks)}")
            print("  per block: " + ", ".join(f"{b['pelvis_mean']:.2f}" for b in blocks) + " px", flush=True)
            per_frame = (rest_long - rest_short) * 1024 / (frames - BLOCK)
            print(f"  peak after the background {per_frame:+.2f} KiB a frame", flush=True)
            failures += ["gaitrs track's memory grew"] * (per_frame > TRACK_GROWTH)
            failures += ["gaitrs track's pelvis drifted"] * _drifted(blocks)
        if "batch" in parts:
            capture = cv2.VideoCapture(str(walks / "long.mp4"))
            writer = cv2.VideoWriter(str(walks / "cut.mp4"), cv2.VideoWriter_fourcc(*"mp4v"), SCENE.fps,
                                     (SCENE.width, SCENE.height))
            for _ in range(2 * BLOCK):
                writer.write(capture.read()[1])
            writer.release()
            capture.release()
            outputs = {}
            for workers in (1, 2):
                start = time.perf_counter()
                result = gaitrs_cli("batch", str(walks), "-o", str(root / f"batch{workers}"), "--workers", str(workers))
                if result.returncode != 0:
                    raise SystemExit(f"gaitrs batch --workers {workers} failed: {result.stderr}")
                outputs[workers] = {f"{video}/{name}": (root / f"batch{workers}" / video / name).read_bytes()
                                    for video in ("long.mp4", "cut.mp4") for name in ("pose.csv", "pose.mot")}
                print(f"gaitrs batch --workers {workers}: {time.perf_counter() - start:.0f} s", flush=True)
            same = outputs[1] == outputs[2]
            print(f"gaitrs batch: pose.csv and pose.mot of both inputs {'identical' if same else 'DIFFER'} with 1 and 2 workers")
            failures += ["gaitrs batch's outputs differ between 1 and 2 workers"] * (not same)
            if "track" in parts:
                alone = (root / "track-long" / "pose.csv").read_bytes() == outputs[1]["long.mp4/pose.csv"]
                print(f"gaitrs batch and gaitrs track: the long video's pose.csv {'identical' if alone else 'DIFFERS'}")
                failures += ["gaitrs batch's pose.csv differs from gaitrs track's"] * (not alone)
    for failure in failures:
        print(f"FAILED: {failure}")
    if arguments.check and failures:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
