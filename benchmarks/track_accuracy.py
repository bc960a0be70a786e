"""Tracking accuracy on synthetic walkers rendered from real motion (not a test).

Renders sequences with gaitrs.synth (both directions, statures 100–250 px, 352×240 and
384×288, several real gaits and builds, sensor noise), observes each frame by its true
silhouette and the pipeline's edge map (gaitrs.edges: Sobel edges of the masked frame and the
silhouette's outline) or, with ``--segment``, by the pipeline's own segmentation of the frames
(LMedS background over the sequence, gaitrs.silhouette.Segmenter), tracks them with gaitrs.Tracker initialized by itself, and prints per-joint mean absolute error,
near and far side apart, the pelvis error, the fraction of frames tracked (of those where some of
the walker is in view), how often the facing found is the true one, frames per second and PEF
evaluations per frame.

    python benchmarks/track_accuracy.py [--sequences 24] [--frames 60] [--segment] [--fit-model] [--smooth HZ] [--set NAME=VALUE …]

``--segment`` observes as ``gaitrs track`` does instead of through the true silhouettes;
``--fit-model`` lets the tracker fit stature and build to the first frames (as ``gaitrs track``
does) instead of giving it the walker's true model. ``--smooth HZ`` measures the poses as ``gaitrs track`` writes them, low-pass filtered at HZ
(gaitrs.smoothing; the walker seen partly, ``partial`` in the rendering, in runs of their own);
``--set`` overrides a gaitrs.TrackConfig field (``--set mirror_far_arm=false``,
``--set polish_rounds=0``) to measure what it does.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import gaitrs
from gaitrs import synth
from gaitrs.edges import edge_map
from gaitrs.results import FrameRecord
from gaitrs.silhouette import Segmenter
from gaitrs.smoothing import smooth_records

JOINTS = ("hip", "knee", "ankle", "shoulder", "elbow")


def sequences(count: int) -> list[tuple[synth.Walker, synth.Scene]]:
    """``count`` walker/scene pairs cycling through directions, statures, sizes and gaits."""
    gaits = gaitrs.gait_cycles.available()
    statures, sizes = (100, 150, 200, 250), ((352, 240), (384, 288))
    pairs = []
    for i in range(count):
        width, height = sizes[i % 2]
        stature = min(statures[(i // 2) % 4], 0.85 * height)
        walker = synth.Walker(stature=stature, width=(0.85, 1.0, 1.15)[i % 3], direction=1 if i % 3 else -1,
                              gait=gaits[i % len(gaits)], phase=(0.37 * i) % 1.0)
        pairs.append((walker, synth.Scene(width, height, seed=i)))
    return pairs


def config_from(settings: list[str]) -> gaitrs.TrackConfig:
    """A TrackConfig from ``NAME=VALUE`` overrides of the defaults."""
    fields = {}
    for setting in settings:
        name, _, value = setting.partition("=")
        default = getattr(gaitrs.TrackConfig(), name)
        fields[name] = value.lower() in ("1", "true", "yes") if isinstance(default, bool) else type(default)(value)
    return gaitrs.TrackConfig(**fields)


def observe(shots: list[synth.SyntheticFrame], segment: bool) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each frame's (mask, edges): the true silhouette and its edge map, or the pipeline's."""
    if not segment:
        return [(shot.mask, edge_map(shot.mask, shot.image)) for shot in shots]
    segmenter = Segmenter.from_frames([shot.image for shot in shots[:: max(1, len(shots) // 41)]])
    return [segmenter(shot.image) for shot in shots]


def run(walker: synth.Walker, scene: synth.Scene, frames: int, config: gaitrs.TrackConfig, options) -> dict:
    """Render and track one sequence (see :func:`track`)."""
    shots = list(synth.render_sequence(walker, scene, frames=frames))
    return track(walker, scene, shots, observe(shots, options.segment), config, options)


def track(walker: synth.Walker, scene: synth.Scene, shots: list[synth.SyntheticFrame],
          observations: list[tuple[np.ndarray, np.ndarray]], config: gaitrs.TrackConfig, options) -> dict:
    """Track one rendered sequence; errors per joint name, pelvis errors, statuses, time, and the
    S of each frame's estimate beside the S of its true pose."""
    model = None if options.fit_model else gaitrs.BodyModel(walker.stature, walker.width)
    tracker = gaitrs.Tracker(model=model, camera=scene.camera(), config=config)
    start = time.perf_counter()
    results, facings = [], []
    for result in tracker.track(observations):
        results.append(result)
        facings.append(result.direction)
    elapsed = time.perf_counter() - start
    poses = smoothed(shots, results, scene.fps, options.smooth)
    errors: dict[str, list[float]] = {name: [] for name in gaitrs.JOINT_NAMES}
    pelvis = []
    for shot, pose in zip(shots, poses):
        if pose is None:
            continue
        pelvis.append(np.hypot(pose.x - shot.pose.x, pose.y - shot.pose.y))
        for name in gaitrs.JOINT_NAMES:
            errors[name].append(abs(getattr(pose, name) - getattr(shot.pose, name)))
    scores = [(r.score, gaitrs.evaluate(mask, edges, shot.pose, tracker.model, scene.camera(), walker.direction).score)
              for (mask, edges), shot, r in zip(observations, shots, results) if r.score is not None]
    present = [r for shot, r in zip(shots, results) if shot.status != "outside"]
    tracked = sum(r.pose is not None for r in present) / len(present)
    return {"errors": errors, "pelvis": pelvis, "tracked": tracked, "seconds": elapsed, "frames": len(results),
            "evaluations": tracker.evaluations, "scores": scores,
            "model": (tracker.model.stature - walker.stature, tracker.model.width - walker.width),
            "near": "r" if walker.direction > 0 else "l",
            "facing": np.mean([f == walker.direction for f, r in zip(facings, results) if r.pose is not None])}


def smoothed(shots: list[synth.SyntheticFrame], results: list, fps: float, cutoff: float) -> list:
    """Each frame's pose as ``gaitrs track`` writes it: low-pass filtered at ``cutoff`` Hz (0: as
    tracked)."""
    records = (FrameRecord(r.index, shot.time_s, r.pose, r.score, r.status, r.direction, shot.status == "partial")
               for shot, r in zip(shots, results))
    return [record.pose for record in smooth_records(records, fps, cutoff)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sequences", type=int, default=24)
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--segment", action="store_true", help="observe by the pipeline's segmentation")
    parser.add_argument("--fit-model", action="store_true", help="fit stature and build instead of giving them")
    parser.add_argument("--smooth", type=float, default=0.0, metavar="HZ",
                        help="low-pass the poses at HZ as gaitrs track writes them (default 0: as tracked)")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    arguments = parser.parse_args()
    config = config_from(arguments.set)
    print(config)
    near = {joint: [] for joint in JOINTS}
    far = {joint: [] for joint in JOINTS}
    pelvis, tracked, seconds, frames, facing, evaluations, models = [], [], 0.0, 0, [], 0, []
    for walker, scene in sequences(arguments.sequences):
        result = run(walker, scene, arguments.frames, config, arguments)
        for joint in JOINTS:
            for side, bucket in ((result["near"], near), ("l" if result["near"] == "r" else "r", far)):
                bucket[joint].extend(result["errors"][f"{joint}_{side}"])
        pelvis.extend(result["pelvis"])
        tracked.append(result["tracked"])
        seconds += result["seconds"]
        frames += result["frames"]
        evaluations += result["evaluations"]
        facing.append(result["facing"])
        models.append(result["model"])
        near_joints = " ".join(f"{joint} {np.mean(result['errors'][f'{joint}_' + result['near']]):5.1f}" for joint in JOINTS)
        print(f"{walker.gait:24} {walker.stature:4.0f} px {walker.direction:+d} {scene.width}x{scene.height}: "
              f"pelvis {np.mean(result['pelvis']):5.2f} px, near° {near_joints}, "
              f"tracked {result['tracked']:.0%}, facing right in {result['facing']:.0%}")
    print(f"\n{arguments.sequences} sequences × {arguments.frames} frames; mean absolute error (degrees):")
    print(f"{'joint':10} {'near':>7} {'far':>7}")
    for joint in JOINTS:
        print(f"{joint:10} {np.mean(near[joint]):7.2f} {np.mean(far[joint]):7.2f}")
    print(f"pelvis     {np.mean(pelvis):7.2f} px")
    if arguments.fit_model:
        stature, width = np.abs(np.array(models)).mean(axis=0)
        print(f"model      stature fitted within {stature:.2f} px, width within {width:.3f} on average")
    print(f"tracked    {np.mean(tracked):7.1%} of frames with the walker in view; "
          f"facing right in {np.mean(facing):.1%} of tracked frames")
    print(f"speed      {frames / seconds:7.1f} frames/s (tracking only, this process, one core)")
    print(f"PEF        {evaluations / frames:7.1f} evaluations per frame (a part or the whole body scored)")


if __name__ == "__main__":
    main()
