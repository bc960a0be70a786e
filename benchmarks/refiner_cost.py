"""The paper's cost claim, measured: force-driven refinement (Algorithm 1, the hierarchical
search) against a particle filter over the whole pose (CONDENSATION, and annealed), behind the
same Tracker and PEF, on the same synthetic sequences as benchmarks/track_accuracy.py (true
silhouettes and the pipeline's edge map, the true body model). For each refiner it prints the
mean absolute error per joint (near / far side), PEF evaluations per frame and frames per second,
the particle filter at several particle counts, so that the count where its accuracy matches the
forces' shows, and the cost ratio there; and the mean whole-body S of each refiner's poses beside
that of the true poses (a refiner can find a lower S than the truth's: the PEF's own limit).

    python benchmarks/refiner_cost.py [--sequences 8] [--frames 40] [--particles 50,100,200,400,800] [--layers 1,3] [--spread 4]
"""

from __future__ import annotations

import argparse

import numpy as np

import gaitrs
from gaitrs import synth
from track_accuracy import JOINTS, observe, sequences, track


def render(pairs, frames: int) -> list:
    """Each sequence rendered once and observed by its true silhouettes: (walker, scene, shots, observations)."""
    rendered = []
    for walker, scene in pairs:
        shots = list(synth.render_sequence(walker, scene, frames=frames))
        rendered.append((walker, scene, shots, observe(shots, segment=False)))
    return rendered


def measure(config: gaitrs.TrackConfig, rendered: list) -> dict:
    """Errors per joint (near, far), evaluations per frame and frames per second of ``config``."""
    near = {joint: [] for joint in JOINTS}
    far = {joint: [] for joint in JOINTS}
    seconds, count, evaluations, scores = 0.0, 0, 0, []
    options = argparse.Namespace(segment=False, fit_model=False, smooth=0.0)
    for walker, scene, shots, observations in rendered:
        result = track(walker, scene, shots, observations, config, options)
        other = "l" if result["near"] == "r" else "r"
        for joint in JOINTS:
            near[joint].extend(result["errors"][f"{joint}_{result['near']}"])
            far[joint].extend(result["errors"][f"{joint}_{other}"])
        seconds += result["seconds"]
        count += result["frames"]
        evaluations += result["evaluations"]
        scores.extend(result["scores"])
    return {"near": {j: float(np.mean(v)) for j, v in near.items()}, "far": {j: float(np.mean(v)) for j, v in far.items()},
            "evaluations": evaluations / count, "fps": count / seconds,
            "score": float(np.mean([s for s, _ in scores])), "true": float(np.mean([t for _, t in scores]))}


def line(name: str, m: dict) -> str:
    joints = " ".join(f"{m['near'][j]:5.1f}/{m['far'][j]:<5.1f}" for j in JOINTS)
    mean = np.mean([m["near"][j] for j in JOINTS] + [m["far"][j] for j in JOINTS])
    legs = np.mean([m[side][j] for side in ("near", "far") for j in ("hip", "knee", "ankle")])
    return f"{name:26} {joints} {mean:6.2f} {legs:6.2f} {m['score']:7.4f} {m['evaluations']:9.0f} {m['fps']:8.1f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sequences", type=int, default=8)
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--particles", default="50,100,200,400,800")
    parser.add_argument("--layers", default="1,3")
    parser.add_argument("--spread", type=float, default=gaitrs.TrackConfig().particle_spread,
                        help="the particles' noise per joint, degrees")
    arguments = parser.parse_args()
    rendered = render(sequences(arguments.sequences), arguments.frames)
    print(f"{arguments.sequences} sequences × {arguments.frames} frames; mean absolute error, degrees, near/far")
    print(f"{'refiner':26} " + " ".join(f"{j:11}" for j in JOINTS) + "   mean   legs       S  PEF/frame  frames/s")
    forces = measure(gaitrs.TrackConfig(), rendered)
    print(f"{'(the true poses)':26} {'':66} {forces['true']:7.4f}")
    print(line("forces (Algorithm 1)", forces))
    target = np.mean(list(forces["near"].values()) + list(forces["far"].values()))
    for layers in (int(v) for v in arguments.layers.split(",")):
        for n in (int(v) for v in arguments.particles.split(",")):
            m = measure(gaitrs.TrackConfig(particles=n, particle_layers=layers, particle_spread=arguments.spread), rendered)
            name = f"{'CONDENSATION' if layers == 1 else f'annealed, {layers} layers'} N={n}"
            mean = np.mean(list(m["near"].values()) + list(m["far"].values()))
            verdict = "matches" if mean <= target else f"{mean - target:+.2f}° worse"
            print(line(name, m) + f"  {verdict}; {m['evaluations'] / forces['evaluations']:.1f}× the evaluations")


if __name__ == "__main__":
    main()
