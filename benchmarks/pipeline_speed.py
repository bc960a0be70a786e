"""End-to-end speed of ``gaitrs track``: decode, background, segmentation, edges, tracking, writing.

Renders a 384×288 synthetic video (textured scene, blur, sensor noise) of a walker 180 px tall
crossing the view ``--crossings`` times, alternately right and left, writes it as mp4 (mp4v),
then runs :func:`gaitrs.pipeline.track_video` on it (every output written: pose.csv,
summary.json, overlay.mp4, angles.png, pose.mot) ``--repeats`` times and prints, for the
fastest run, the seconds per stage from ``summary.json``, milliseconds per frame and frames
per second: end to end, and per frame once the background is made (what a longer video
approaches), and the CPU time the process used. Decoding and segmentation run in a thread beside tracking and writing, so the
stages add up to more than the total.

    python benchmarks/pipeline_speed.py [--crossings 6] [--repeats 3]
"""

from __future__ import annotations

import argparse
import os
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
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as folder:
        video = Path(folder) / "walks.mp4"
        frames = render_crossings(video, args.crossings, synth.Scene(seed=3))
        runs = []
        for repeat in range(args.repeats):
            cpu = time.process_time()
            result = track_video(video, Path(folder) / f"out{repeat}", TrackOptions())
            runs.append((result, time.process_time() - cpu))
    best, cpu = min(runs, key=lambda run: run[0].summary["seconds"]["total"])
    seconds = best.summary["seconds"]
    print(f"{frames} frames of 384×288 ({args.crossings} crossings, walker 180 px), best of {args.repeats} runs")
    for stage in STAGES:
        print(f"  {stage:<13} {seconds[stage]:7.3f} s  {seconds[stage] / frames * 1e3:6.2f} ms/frame")
    total, after = seconds["total"], seconds["total"] - seconds["background"]
    print(f"  {'total':<13} {total:7.3f} s  {total / frames * 1e3:6.2f} ms/frame = {frames / total:.0f} frames/s end to end")
    print(f"  {'per frame':<13} {after:7.3f} s  {after / frames * 1e3:6.2f} ms/frame = {frames / after:.0f} frames/s "
          "once the background is made")
    print(f"  CPU time      {cpu:7.3f} s  {cpu / frames * 1e3:6.2f} ms/frame, both cores together "
          f"(load average before the runs: {load:.2f}; other work on the machine slows the wall times)")
    print(f"  passes: {[(p.first, p.last, p.motion, p.facing) for p in best.passes]}")


if __name__ == "__main__":
    main()
