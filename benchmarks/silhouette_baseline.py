"""The silhouette baseline on real labels (not a test): the USF gait gallery's 731 samples of 71
subjects, each sample's mean silhouette compared by Euclidean distance (as it is, and
cohort-normalized as ``gaitrs recognize`` does by default), leave-one-out CMC and EER through
gaitrs.recognition's evaluation.

    python benchmarks/silhouette_baseline.py [--data ../shared/data]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from gaitrs.recognition.baseline import USF_GALLERY, silhouette_baseline

RANKS = (1, 5, 10, 20)


def main() -> None:
    default = Path(os.environ.get("GAITRS_SHARED_DATA", Path(__file__).resolve().parents[1] / ".." / "shared" / "data"))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=default, help="the shared data folder")
    arguments = parser.parse_args()
    for normalize in ("none", "cohort"):
        scores = silhouette_baseline(arguments.data / USF_GALLERY, max(RANKS), normalize)
        cmc = ", ".join(f"rank {r} {scores.cmc[r - 1]:.1%}" for r in RANKS)
        print(f"mean silhouette, Euclidean, normalization {normalize}, {scores.probes} probes: {cmc}; "
              f"EER {scores.eer:.1%} ({scores.genuine_pairs} genuine, {scores.impostor_pairs} impostor pairs)")


if __name__ == "__main__":
    main()
