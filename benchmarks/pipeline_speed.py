"""End-to-end speed of ``gaitrs track``: decode, background, segmentation, edges, tracking, writing.

Renders a 384×288 synthetic video (textured scene, blur, sensor noise) of a walker 180 px tall
crossing the view ``--crossings`` times, alternately right and left, writes it as mp4 (mp4v),
then runs :func:`gaitrs.pipeline.track_video` on it (every output written: pose.csv,
summary.json, overlay.mp4, angles.png, pose.mot) once to warm up (the first run in a process
also imports matplotlib, makes the plot's figure, which later runs reuse, and touches fresh
memory; ``gaitrs track`` pays that, a batch worker once) and ``--repeats`` times more, and prints the seconds per stage from ``summary.json``:
milliseconds per frame on the clock of the fastest run, and of CPU (the thread running the
stage; the background's is the process's, as it runs alone) as the median over the runs;
frames per second, end to end and per frame once the background is made (what a longer video
approaches); and the CPU of the tracker's own thread, the pipeline's critical path. Decoding
and segmentation run in a thread beside tracking and writing, so the stages' wall times add up
to more than the total. The CPU times hardly depend on other work on the machine, the wall
times do: the load average is printed before and after. ``--keep FOLDER`` keeps the video and
each run's outputs there (to compare ``pose.csv``).

    python benchmarks/pipeline_speed.py [--crossings 6] [--repeats 5] [--keep FOLDER]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import statistics
import tempfile
import time
from pathlib import Path

import cv2

from gaitrs import synth
from gaitrs.pipeline import STAGES, TrackOptions, track_video


def render_crossings(path: Path, crossings: int, scene: synth.Scene) -> int:
    """Write ``crossings`` walks across ``scene``, alternating direction, to ``path``; frames."""
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), scene.fps, (scene.width, scene.height))
    frames = 0
    for crossing in range(crossings):
        walker = synth.Walker(stature=180, direction=1 if crossing % 2 == 0 else -1, phase=0.3 * crossing)
        for frame in synth.render_sequence(walker, scene):
            writer.write(frame.image)
            frames += 1
    writer.release()
    return frames


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--crossings", type=int, default=6)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--keep", type=Path, default=None, help="keep the video and the outputs in this folder")
    args = parser.parse_args()
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() if args.keep is None else contextlib.nullcontext(args.keep) as folder:
        Path(folder).mkdir(parents=True, exist_ok=True)
        video = Path(folder) / "walks.mp4"
        frames = render_crossings(video, args.crossings, synth.Scene(seed=3))
        track_video(video, Path(folder) / "warm-up", TrackOptions())
        runs, threads = [], []
        for repeat in range(args.repeats):
            thread = time.thread_time()
            runs.append(track_video(video, Path(folder) / f"out{repeat}", TrackOptions()))
            threads.append(time.thread_time() - thread)
    best = min(runs, key=lambda run: run.summary["seconds"]["total"])
    seconds = best.summary["seconds"]
    cpu = {stage: statistics.median(run.summary["cpu_seconds"][stage] for run in runs) for stage in (*STAGES, "total")}
    print(f"{frames} frames of 384×288 ({args.crossings} crossings, walker 180 px), after a warm-up run: the "
          f"fastest of {args.repeats} on the clock, the median CPU")
    print(f"  {'stage':<13} {'wall s':>7}  {'ms/frame':>8}  {'CPU ms/frame':>12}")
    for stage in STAGES:
        print(f"  {stage:<13} {seconds[stage]:7.3f}  {seconds[stage] / frames * 1e3:8.2f}  {cpu[stage] / frames * 1e3:12.2f}")
    total, after = seconds["total"], seconds["total"] - seconds["background"]
    print(f"  {'total':<13} {total:7.3f}  {total / frames * 1e3:8.2f}  {cpu['total'] / frames * 1e3:12.2f}"
          f"  = {frames / total:.0f} frames/s end to end (CPU: the process's, both cores together)")
    print(f"  {'per frame':<13} {after:7.3f}  {after / frames * 1e3:8.2f}  {'':12}  = {frames / after:.0f} frames/s "
          "once the background is made")
    main = statistics.median(threads)
    print(f"  the tracker's thread (background, tracking, the files after): CPU {main:.3f} s, "
          f"{main / frames * 1e3:.2f} ms/frame")
    print(f"  load average before the runs {load:.2f}, after {os.getloadavg()[0]:.2f} "
          "(other work on the machine slows the wall times)")
    print(f"  passes: {[(p.first, p.last, p.motion, p.facing) for p in best.passes]}")


if __name__ == "__main__":
    main()
