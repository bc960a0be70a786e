"""Speed of ``gaitrs batch`` with one worker process against two, on synthetic videos.

Renders ``--videos`` synthetic walks (384×288, 25 frames/s, walkers 150–200 px of the eight
real gaits, both directions, textured scene, blur and noise) of ``--frames`` frames each into a
tree, then runs ``gaitrs batch TREE -o OUT --workers N --quiet`` as a user does (a fresh output
folder each time, so nothing is skipped), ``--repeats`` times each of: one worker as by default
(its stages side by side in threads), one worker with ``--no-threaded`` (its stages in turn, as
each of two workers runs them by default) and two workers as by default. Prints every run's
wall-clock seconds, with the 1-minute load average and the cores free before it (two processes
spin for half a second of CPU each: the shares of a core they got), the best and the median per
configuration, and two speed-ups (best over best, median over median): the pool's, two workers
against one worker running the same way, and the batch's, two workers against one worker as
each runs by default. Checks that every run wrote the same pose.csv files, byte for byte. The
machine may be shared: a speed-up means something only where about two cores were free.

    python benchmarks/batch_speed.py [--videos 8] [--frames 150] [--repeats 3]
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

from gaitrs import gait_cycles, synth


def render_tree(root: Path, videos: int, frames: int) -> None:
    """Write ``videos`` synthetic walks of ``frames`` frames under ``root``, two per folder."""
    gaits = gait_cycles.available()
    for number in range(videos):
        walker = synth.Walker(stature=150 + 25 * (number % 3), gait=gaits[number % len(gaits)],
                              direction=1 if number % 2 == 0 else -1, phase=0.17 * number)
        synth.write_sequence(root / f"group{number // 2}", walker, synth.Scene(seed=number), frames,
                             video_name=f"walk{number}.mp4")


_SPIN = """
import time
wall, cpu = time.perf_counter(), time.process_time()
while time.process_time() < cpu + 0.5:
    pass
print((time.process_time() - cpu) / (time.perf_counter() - wall))
"""


def free_cores() -> float:
    """About how many cores are free: two processes spin for 0.5 s of CPU each at once; the sum
    of the shares of a core they got (2 on an idle machine of two cores)."""
    spinners = [subprocess.Popen([sys.executable, "-c", _SPIN], stdout=subprocess.PIPE, text=True) for _ in range(2)]
    return sum(float(spinner.communicate()[0]) for spinner in spinners)


RUNS = {"1 worker, threaded": (1, []), "1 worker, in turn": (1, ["--no-threaded"]), "2 workers": (2, [])}
"""The configurations run: workers and extra arguments."""


def run_batch(tree: Path, out: Path, workers: int, extra: list[str]) -> float:
    """Wall-clock seconds of one ``gaitrs batch`` run."""
    start = time.perf_counter()
    result = subprocess.run([sys.executable, "-m", "gaitrs", "batch", str(tree), "-o", str(out), "--workers",
                             str(workers), "--quiet", *extra], capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if result.returncode != 0:
        raise SystemExit(f"gaitrs batch failed ({result.returncode}): {result.stderr}")
    return seconds


def pose_files(out: Path) -> dict[str, bytes]:
    return {str(path.relative_to(out)): path.read_bytes() for path in sorted(out.rglob("pose.csv"))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--videos", type=int, default=8)
    parser.add_argument("--frames", type=int, default=150)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        tree = Path(folder) / "tree"
        render_tree(tree, args.videos, args.frames)
        times: dict[str, list[float]] = {name: [] for name in RUNS}
        reference = None
        for repeat in range(args.repeats):
            for number, (name, (workers, extra)) in enumerate(RUNS.items()):
                load, free = os.getloadavg()[0], free_cores()
                out = Path(folder) / f"out-{number}-{repeat}"
                seconds = run_batch(tree, out, workers, extra)
                times[name].append(seconds)
                files = pose_files(out)
                reference = reference or files
                same = "same pose.csv" if files == reference else "DIFFERENT pose.csv"
                print(f"run {repeat + 1}, {name:18}: {seconds:6.2f} s "
                      f"(load {load:.2f}, {free:.1f} cores free before; {same})", flush=True)
    total = args.videos * args.frames
    print(f"{args.videos} videos × {args.frames} frames (384×288) = {total} frames, {os.cpu_count()} cores")
    for name, runs in times.items():
        print(f"  {name:18}: best {min(runs):6.2f} s ({total / min(runs):5.1f} frames/s), "
              f"median {statistics.median(runs):6.2f} s")
    for what, one in (("the pool's", "1 worker, in turn"), ("the batch's", "1 worker, threaded")):
        print(f"  {what} speed-up, 2 workers over {one}: {min(times[one]) / min(times['2 workers']):.2f}× best over "
              f"best, {statistics.median(times[one]) / statistics.median(times['2 workers']):.2f}× median over median")


if __name__ == "__main__":
    main()
