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
a vfork and exec into it, and this parent holds the rendered frames.) For ``gaitrs track`` it is
also split in two: the background's (:meth:`gaitrs.observe.Observer.prepare`: 41 frames sampled,
the same for any length, and varying by some tens of MiB from run to run with the timing of its
two threads), after which the mark is reset (``/proc/self/clear_refs``), and the rest's: tracking,
the overlay, and writing the files, where anything that grows with the video would show.

Prints each run's seconds and peak RSS in MiB, then per frame count the median and range.

    python benchmarks/track_memory.py [--frames 1000,20000] [--repeats 3] [--only track|tracker]
"""

from __future__ import annotations

import argparse
import os
import statistics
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

def _high_water():
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) for line in status if line.startswith("VmHWM:"))

_marks = []
atexit.register(lambda: print("peak-rss-kib", *_marks, _high_water(), file=sys.stderr))
"""

_TRACK_CHILD = _PEAK + r"""
from gaitrs.observe import Observer

_prepare = Observer.prepare.__func__

def _prepare_then_reset(cls, *arguments, **options):
    prepared = _prepare(cls, *arguments, **options)
    _marks.append(_high_water())
    with open("/proc/self/clear_refs", "w") as clear:
        clear.write("5")  # the high-water mark from here on
    return prepared

Observer.prepare = classmethod(_prepare_then_reset)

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


def peak_rss(code: str, *arguments: str) -> tuple[float, list[float]]:
    """Run ``python -c code arguments``; its wall-clock seconds and the high-water marks it
    reported, in MiB."""
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-c", code, *arguments], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    seconds = time.perf_counter() - start
    lines = result.stderr.splitlines()
    if result.returncode != 0 or not lines or not lines[-1].startswith("peak-rss-kib "):
        raise SystemExit(f"{' '.join(arguments)} failed ({result.returncode}): {result.stderr}")
    return seconds, [int(kib) / 1024 for kib in lines[-1].split()[1:]]


def _spread(values: list[float]) -> str:
    return f"{min(values):.1f}" if len(values) == 1 else f"{statistics.median(values):.1f} ({min(values):.1f}–{max(values):.1f})"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", default="1000,20000", help="comma-separated frame counts")
    parser.add_argument("--repeats", type=int, default=1, help="runs per frame count")
    parser.add_argument("--only", choices=("track", "tracker"), default=None)
    args = parser.parse_args()
    counts = [int(count) for count in args.frames.split(",")]
    peaks: dict[tuple[str, int], list[tuple[float, float]]] = {}
    with tempfile.TemporaryDirectory() as folder:
        for frames in counts:
            video = Path(folder) / f"walks{frames}.mp4"
            if args.only in (None, "track"):
                write_video(video, frames, synth.Scene(seed=3))
            for _ in range(args.repeats):
                if args.only in (None, "track"):
                    load = os.getloadavg()[0]
                    seconds, (background, rest) = peak_rss(_TRACK_CHILD, "track", str(video), "-o",
                                                           str(Path(folder) / f"out{frames}"), "--quiet")
                    peaks.setdefault(("gaitrs track", frames), []).append((max(background, rest), rest))
                    print(f"gaitrs track, {frames} frames: {seconds:.1f} s, peak RSS {max(background, rest):.1f} MiB: "
                          f"background {background:.1f}, after it {rest:.1f} (load {load:.2f} before)", flush=True)
                if args.only in (None, "tracker"):
                    load = os.getloadavg()[0]
                    seconds, (peak,) = peak_rss(_TRACKER_CHILD, str(frames), str(WALKER_STATURE), str(CROSSINGS))
                    peaks.setdefault(("Tracker.track", frames), []).append((peak, peak))
                    print(f"Tracker.track, {frames} frames: {seconds:.1f} s, peak RSS {peak:.1f} MiB "
                          f"(load {load:.2f} before)", flush=True)
            video.unlink(missing_ok=True)
    print("peak RSS in MiB, median (least–most) over the runs:")
    for (name, frames), runs in peaks.items():
        after = f", after the background {_spread([r for _, r in runs])}" if name == "gaitrs track" else ""
        print(f"  {name:<14} {frames:>6} frames: {_spread([p for p, _ in runs])}{after}")


if __name__ == "__main__":
    main()
