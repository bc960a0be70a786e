"""Peak resident memory of ``gaitrs track`` and of :class:`gaitrs.Tracker` streaming, as the
input grows (1,000 against 20,000 frames by default).

``gaitrs track``: a 384×288 synthetic video (textured scene, blur, sensor noise, 25 frames/s;
a walker 180 px tall crossing the view, alternately right and left, six crossings rendered once
and written over and over up to the frame count, as a long recording of many passes) is
written as mp4 (mp4v), then ``gaitrs track VIDEO -o OUT --quiet`` (:func:`gaitrs.cli.main`)
runs in a child process.

``Tracker``: a child process renders the walker's true silhouettes on the fly (the body model's
own, edges by :func:`gaitrs.edge_map`), streams them through :meth:`gaitrs.Tracker.track` and
keeps nothing.

Each child's peak RSS is its own high-water mark, ``VmHWM`` in ``/proc/self/status`` (Linux),
read as it ends. (Not ``wait4``'s ``ru_maxrss``: Linux carries the parent's high-water mark over
a vfork and exec into it, and this parent holds the rendered frames.)

Prints, per frame count, the seconds and the peak RSS in MiB, and the growth per 1,000 frames.

    python benchmarks/track_memory.py [--frames 1000,20000] [--only track|tracker]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import cv2

from gaitrs import synth

WALKER_STATURE = 180.0
CROSSINGS = 6

_PEAK = r"""
import atexit, sys

def _peak():
    with open("/proc/self/status") as status:
        kib = next(int(line.split()[1]) for line in status if line.startswith("VmHWM:"))
    print(f"peak-rss-kib {kib}", file=sys.stderr)

atexit.register(_peak)
"""

_TRACK_CHILD = _PEAK + r"""
from gaitrs.cli import main
sys.exit(main(sys.argv[1:]))
"""

_TRACKER_CHILD = _PEAK + r"""
import itertools
import gaitrs
from gaitrs import synth

frames, stature, crossings = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
scene = synth.Scene()
camera = scene.camera()

def walks():
    for crossing in itertools.count():
        walker = synth.Walker(stature=stature, direction=1 if crossing % 2 == 0 else -1, phase=0.3 * (crossing % crossings))
        model = gaitrs.BodyModel(walker.stature, walker.width)
        for pose in synth.trajectory(walker, scene, synth.crossing_frames(walker, scene)):
            mask, _ = gaitrs.render(model, pose, camera, walker.direction)
            yield mask, gaitrs.edge_map(mask)

tracked = sum(1 for _ in gaitrs.Tracker(camera=camera).track(itertools.islice(walks(), frames)))
assert tracked == frames, tracked
"""


def write_video(path: Path, frames: int, scene: synth.Scene) -> None:
    """``frames`` frames of :data:`CROSSINGS` crossings, rendered once and repeated, to ``path``."""
    rendered = []
    for crossing in range(CROSSINGS):
        walker = synth.Walker(stature=WALKER_STATURE, direction=1 if crossing % 2 == 0 else -1, phase=0.3 * crossing)
        rendered += [frame.image for frame in synth.render_sequence(walker, scene)]
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), scene.fps, (scene.width, scene.height))
    for index in range(frames):
        writer.write(rendered[index % len(rendered)])
    writer.release()


def peak_rss(code: str, *arguments: str) -> tuple[float, float]:
    """Run ``python -c code arguments``; its wall-clock seconds and peak resident memory in MiB."""
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-c", code, *arguments], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    seconds = time.perf_counter() - start
    lines = result.stderr.splitlines()
    if result.returncode != 0 or not lines or not lines[-1].startswith("peak-rss-kib "):
        raise SystemExit(f"{' '.join(arguments)} failed ({result.returncode}): {result.stderr}")
    return seconds, int(lines[-1].split()[1]) / 1024


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", default="1000,20000", help="comma-separated frame counts")
    parser.add_argument("--only", choices=("track", "tracker"), default=None)
    args = parser.parse_args()
    counts = [int(count) for count in args.frames.split(",")]
    results: dict[str, list[tuple[int, float, float]]] = {"gaitrs track": [], "Tracker.track": []}
    with tempfile.TemporaryDirectory() as folder:
        for frames in counts:
            load = os.getloadavg()[0]
            if args.only in (None, "track"):
                video = Path(folder) / f"walks{frames}.mp4"
                write_video(video, frames, synth.Scene(seed=3))
                out = Path(folder) / f"out{frames}"
                results["gaitrs track"].append((frames, *peak_rss(_TRACK_CHILD, "track", str(video), "-o", str(out),
                                                                  "--quiet")))
                video.unlink()
                print(f"gaitrs track, {frames} frames: {results['gaitrs track'][-1][1]:.1f} s, "
                      f"peak RSS {results['gaitrs track'][-1][2]:.1f} MiB (load {load:.2f} before)", flush=True)
            if args.only in (None, "tracker"):
                results["Tracker.track"].append((frames, *peak_rss(_TRACKER_CHILD, str(frames), str(WALKER_STATURE),
                                                                   str(CROSSINGS))))
                print(f"Tracker.track, {frames} frames: {results['Tracker.track'][-1][1]:.1f} s, "
                      f"peak RSS {results['Tracker.track'][-1][2]:.1f} MiB (load {load:.2f} before)", flush=True)
    for name, runs in results.items():
        if len(runs) >= 2:
            (few, _, low), (many, _, high) = runs[0], runs[-1]
            print(f"{name}: {low:.1f} MiB at {few} frames, {high:.1f} MiB at {many} frames: "
                  f"{(high - low) / (many - few) * 1000:+.2f} MiB per 1,000 frames")


if __name__ == "__main__":
    main()
