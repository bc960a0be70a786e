"""The silhouettes ``gaitrs track`` sees, against the true masks of the foreign walks (not a test).

Each of ``--walks`` walks of :mod:`gaitrs.foreign` (rendered once into ``--dir``, as
``benchmarks/foreign_accuracy.py`` does) is observed as ``gaitrs track`` observes a video
(:class:`gaitrs.observe.Observer`: the LMedS background, the segmenter, its defaults) and each
frame's mask compared with the true one where the walker is wholly in view: the intersection
over union, its median and 5th percentile per walk and over all frames; and the stature the
pipeline measures (:func:`gaitrs.observe.estimate_stature` on the frames it samples) against
the true one. Walks drawn with clothes close in colour to the wall are marked ``low contrast``.

    python benchmarks/foreign_segmentation.py [--walks 24] [--first-seed 0] [--dir DIR]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import cv2
import numpy as np

from gaitrs._timing import StageTimes
from gaitrs.frames import open_frames
from gaitrs.observe import DEFAULT_RESIZE, Observer, estimate_stature
from gaitrs.pipeline import STAGES
from gaitrs.posecsv import read_pose_csv

from foreign_accuracy import walks


def ious(folder: Path) -> tuple[np.ndarray, float | None]:
    """Each visible frame's mask IoU against the truth, and the stature measured."""
    visible = {row.frame for row in read_pose_csv(folder / "truth.csv") if row.status == "visible"}
    observer, samples = Observer.prepare(open_frames(folder / "walk.avi"), DEFAULT_RESIZE, StageTimes(STAGES))
    if observer.scale != 1.0:
        raise SystemExit(f"{folder}: processed at a scale of {observer.scale}; the masks are compared unscaled")
    out = []
    for seen in observer:
        if seen.index not in visible:
            continue
        truth = cv2.imread(str(folder / "masks" / f"{seen.index:06d}.png"), cv2.IMREAD_GRAYSCALE) > 0
        found = seen.mask > 0
        union = (truth | found).sum()
        out.append((truth & found).sum() / union if union else 1.0)
    return np.array(out), estimate_stature(samples)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--walks", type=int, default=24)
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--dir", type=Path, default=Path.home() / ".cache" / "gaitrs" / "foreign")
    arguments = parser.parse_args()
    every, statures = [], []
    for walk, folder in walks(arguments.first_seed, arguments.walks, arguments.dir / "walks"):
        iou, stature = ious(folder)
        low = json.loads((folder / "walk.json").read_text())["walk"]["low_contrast"]
        ratio = stature / walk.stature if stature is not None else float("nan")
        every.append(iou)
        statures.append(ratio)
        print(f"{folder.name} {walk.stature:5.0f} px{' low contrast' if low else '':13}: IoU median {np.median(iou):.3f}, "
              f"5th percentile {np.percentile(iou, 5):.3f}; stature measured {ratio:.1%} of the truth", flush=True)
    pooled, ratios = np.concatenate(every), np.array(statures)
    print(f"\n{len(every)} walks, {len(pooled)} frames: IoU median {np.median(pooled):.3f}, 5th percentile "
          f"{np.percentile(pooled, 5):.3f}; stature within 5 % of the truth on {np.sum(np.abs(ratios - 1) <= 0.05)} "
          f"of {len(ratios)} walks (measured / true {np.nanmin(ratios):.1%} … {np.nanmax(ratios):.1%})")


if __name__ == "__main__":
    main()
