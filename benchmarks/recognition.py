"""Gait recognition end to end on a synthetic gallery (not a test).

Makes subjects with bodies and gaits of their own drawn from real motion
(:mod:`gaitrs.recognition.gallery`), renders several sequences of each (seed, phase, direction
and distance vary), writes each as a video and runs ``gaitrs track`` on it (the whole pipeline:
background, segmentation, tracking, the body model fitted), or with ``--observe truth`` observes
each frame by its true silhouette and the edges of the masked frame (:func:`gaitrs.edges.edge_map`)
and tracks it with :class:`gaitrs.Tracker` (fitting stature and build itself); then runs
``gaitrs recognize`` on the folders with the Euclidean and the shift-tolerant distance, each with
the default cohort normalization and reliability-weighted fusion, with the plain sum rule, and as
the paper (neither), and prints rank-1, CMC and EER for dynamic, static and
fused features, with cadence and stride errors against the truth. Track folders already in
``-o DIR`` are reused, so a second run only recognizes.

    python benchmarks/recognition.py [--subjects 20] [--sequences 4] [--seed 0] [--observe truth] [-o DIR]

20 × 4 takes 5–6 minutes of CPU through video (about 3 on true silhouettes), most of it tracking.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import tempfile
from pathlib import Path

import numpy as np

from gaitrs.cli import main as gaitrs
from gaitrs.recognition import gallery
from gaitrs.recognition.synthetic_tracks import OBSERVATIONS, TRUTH_FILE, track_synthetic

RANKS = (1, 2, 3, 5)
SETTINGS = (("cohort", "reliability"), ("cohort", "sum"), ("none", "sum"))
"""(normalization, fusion): gaitrs recognize's default, without the reliability weights, the paper's."""


def build(out: Path, subjects: int, sequences: int, seed: int, observe: str) -> Path:
    """Track every sequence of every subject into ``out/tracks``; write ``out/labels.csv``."""
    tracks = out / "tracks"
    labels = [("sequence", "subject")]
    for subject in gallery.make_subjects(subjects, seed):
        for i, (walker, scene) in enumerate(gallery.sequences_of(subject, sequences, seed * 1000 + int(subject.name[1:]))):
            name = f"{subject.name}_{i}"
            if not (tracks / name / TRUTH_FILE).is_file():
                track_synthetic(tracks / name, walker, scene, observe=observe)
            labels.append((name, subject.name))
    with open(out / "labels.csv", "w", newline="") as file:
        csv.writer(file).writerows(labels)
    return tracks


def truth_errors(tracks: Path, report: dict) -> tuple[float, float]:
    """Mean absolute cadence error (steps/min) and stride error (% of the truth)."""
    cadence, stride = [], []
    for entry in report["sequences"]:
        truth = json.loads((tracks / entry["sequence"] / TRUTH_FILE).read_text())
        for found in entry["passes"]:
            cadence.append(found["cadence"] - truth["cadence"])
            stride.append(found["stride_px"] / truth["stride_px"] - 1.0)
    return float(np.mean(np.abs(cadence))), float(100 * np.mean(np.abs(stride)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--subjects", type=int, default=20)
    parser.add_argument("--sequences", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--observe", choices=OBSERVATIONS, default="video",
                        help="a video through gaitrs track (default), or true silhouettes and their edges")
    parser.add_argument("-o", "--output", type=Path, default=None, help="keep the track folders here")
    arguments = parser.parse_args()
    out = arguments.output or Path(tempfile.mkdtemp(prefix="gaitrs-recognition-"))
    out.mkdir(parents=True, exist_ok=True)
    tracks = build(out, arguments.subjects, arguments.sequences, arguments.seed, arguments.observe)
    print(f"{arguments.subjects} subjects × {arguments.sequences} sequences, observed by {arguments.observe}, "
          f"tracked into {tracks}")
    for (normalize, fusion), distance in itertools.product(SETTINGS, ("euclidean", "shift")):
        result = out / f"recognized-{distance}-{normalize}-{fusion}"
        status = gaitrs(["recognize", str(tracks), "--labels", str(out / "labels.csv"), "-o", str(result),
                         "--distance", distance, "--normalize", normalize, "--fusion", fusion])
        if status not in (0, 3):  # 3: warnings, printed
            raise SystemExit(status)
        report = json.loads((result / "report.json").read_text())
        print(f"\ndynamic distance {distance}, normalization {normalize}, fusion {fusion}, "
              f"{report['fused']['probes']} probes:")
        for name in ("dynamic", "static", "fused"):
            figures = report[name]
            cmc = ", ".join(f"rank {r} {figures['cmc'][r - 1]:.1%}" for r in RANKS)
            print(f"  {name:8} {cmc}; EER {figures['eer']:.1%}")
    cadence, stride = truth_errors(tracks, report)
    print(f"\ngait parameters against the truth: cadence {cadence:.2f} steps/min, stride {stride:.2f} % (mean abs error)")


if __name__ == "__main__":
    main()
