"""Loss and recovery: ``gaitrs track`` on synthetic walks with a disturbance and known truth
(not a test; ``tests/test_recovery.py`` asserts bounds on the same walks).

Each walk of :mod:`gaitrs.disturbances` (a pillar the walker passes behind, a panel crossing in
front of her, black frames, the walker leaving the view and coming back, a second person
crossing behind her, the light dropping to 60 %) is rendered (480×240, 25 frames/s, a walker
120 px tall, 130 frames), written as mp4 and tracked by :func:`gaitrs.track_video` as ``gaitrs
track`` does: background, segmentation, the body model fitted, tracking; the poses as fitted
(``--smooth 0``: the low-pass spreads a hidden frame's error over its neighbours, and what is
measured is the tracker's finding her again). For each it prints the
disturbed frames; how many frames after them the tracker takes to find the walker again
(:data:`gaitrs.disturbances.BACK_PELVIS`) and to have her legs right again
(:data:`gaitrs.disturbances.BACK_LEGS`); the mean absolute error of the ten joints and of the
pelvis before, during and after; what statuses the frames got; and how many of the frames at
least half hidden were marked so (a status other than tracked, initialized or recovered).

    python benchmarks/recovery.py [--kinds pillar,blank,…] [--seeds 0,1,2] [--keep DIR]

``--seeds`` renders each walk again with another scene texture, noise, gait phase and
direction (odd seeds walk right to left); the table then gives each seed's row, and a second
table sums them up per disturbance.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
from pathlib import Path

from gaitrs import disturbances
from gaitrs.pipeline import TrackOptions, track_video
from gaitrs.posecsv import read_pose_csv

AT = {"exit": 45}
"""Where each disturbance begins, frame; 60 for the others."""


def walk(kind: str, seed: int) -> disturbances.Disturbance:
    """The walk of ``kind`` for ``seed``: seed 0 is the default, others vary the scene, the gait's
    phase and the direction."""
    walker = dataclasses.replace(disturbances.WALKER, phase=(0.37 * seed) % 1.0, direction=1 if seed % 2 == 0 else -1)
    scene = dataclasses.replace(disturbances.SCENE, seed=disturbances.SCENE.seed + seed)
    return disturbances.Disturbance(kind, at=AT.get(kind, 60), walker=walker, scene=scene)


def run(disturbance: disturbances.Disturbance, folder: Path) -> disturbances.Recovery:
    """Render, track and assess one walk in ``folder``."""
    shots = disturbances.write(folder, disturbance)
    track_video(folder / "walk.mp4", folder / "out", TrackOptions(smooth=0))
    return disturbances.assess(disturbance, shots, read_pose_csv(folder / "out" / "pose.csv"))


def _number(value: float | None, digits: int = 1) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def _statuses(errors: disturbances.Errors) -> str:
    return ", ".join(f"{name} {count}" for name, count in errors.statuses.items())


def row(result: disturbances.Recovery, seed: int) -> str:
    """One Markdown table row."""
    windows = (result.before, result.during, result.after)
    joints = " / ".join(_number(w.joints) for w in windows)
    pelvis = " / ".join(_number(w.pelvis) for w in windows)
    back = " / ".join("never" if n is None else str(n) for n in (result.recovery, result.legs))
    marked = f"{result.marked} of {result.hidden}" if result.hidden else "—"
    return (f"| {result.kind} | {seed} | {result.start}–{result.end - 1} | {back} | {joints} | {pelvis} | "
            f"{_statuses(result.during)} | {marked} | {result.false_marks} | {_statuses(result.after)} |")


def _range(values: list[int | None]) -> str:
    if any(value is None for value in values):
        return f"never in {sum(value is None for value in values)}"
    low, high = min(values), max(values)
    return str(low) if low == high else f"{low}–{high}"


def _mean(values: list[float | None]) -> str:
    known = [value for value in values if value is not None]
    return "—" if not known else f"{sum(known) / len(known):.1f}"


def summary(kind: str, results: list[disturbances.Recovery]) -> str:
    """One Markdown row over the seeds: the ranges of the frames to recover, the mean errors,
    the statuses of the disturbed frames summed, the half-hidden frames marked."""
    windows = ("before", "during", "after")
    joints = " / ".join(_mean([getattr(r, w).joints for r in results]) for w in windows)
    pelvis = " / ".join(_mean([getattr(r, w).pelvis for r in results]) for w in windows)
    statuses: dict[str, int] = {}
    for result in results:
        for name, count in result.during.statuses.items():
            statuses[name] = statuses.get(name, 0) + count
    hidden = sum(r.hidden for r in results)
    marked = f"{sum(r.marked for r in results)} of {hidden}" if hidden else "—"
    frames = sum(r.before.frames for r in results)
    return (f"| {kind} | {_range([r.end - r.start for r in results])} | {_range([r.recovery for r in results])} / "
            f"{_range([r.legs for r in results])} | {joints} | {pelvis} | "
            f"{', '.join(f'{name} {count}' for name, count in sorted(statuses.items()))} | {marked} | "
            f"{sum(r.false_marks for r in results)} of {frames} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kinds", default=",".join(disturbances.KINDS), help="comma-separated disturbances")
    parser.add_argument("--seeds", default="0", help="comma-separated seeds")
    parser.add_argument("--keep", type=Path, default=None, help="keep the walks and their tracks in this folder")
    arguments = parser.parse_args()
    kinds = arguments.kinds.split(",")
    seeds = [int(seed) for seed in arguments.seeds.split(",")]
    print("| disturbance | seed | disturbed frames | frames to recover: position / legs | joints °, before / during / after "
          "| pelvis px, before / during / after | statuses during | half-hidden frames marked "
          "| marked before | statuses after |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as temporary:
        root = arguments.keep or Path(temporary)
        results = {kind: [] for kind in kinds}
        for kind in kinds:
            for seed in seeds:
                results[kind].append(run(walk(kind, seed), root / f"{kind}-{seed}"))
                print(row(results[kind][-1], seed), flush=True)
    if len(seeds) > 1:
        print(f"\nover seeds {arguments.seeds}: ranges of the disturbed frames' count and of the frames to recover, "
              "mean errors, the disturbed frames' statuses summed")
        print("| disturbance | frames disturbed | frames to recover: position / legs | joints °, before / during / after "
              "| pelvis px, before / during / after | statuses of the disturbed frames | half-hidden frames marked "
              "| frames before it marked |")
        print("|---|---|---|---|---|---|---|---|")
        for kind in kinds:
            print(summary(kind, results[kind]))


if __name__ == "__main__":
    main()
