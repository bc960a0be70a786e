"""The tracker on real silhouettes with real leg crossings (not a test): Weizmann's 10 walks.

``../shared/data/silhouettes/weizmann_masks.mat`` (Gorelick et al., *Actions as Space-Time
Shapes*, PAMI 2007; research use) holds 144 × 180 silhouettes of 9 people walking side-on, both
directions, 25 frames/s, 60–77 px tall. Each walk is tracked as silhouette input
(:meth:`gaitrs.Tracker.track` on the masks and their outlines, the body model fitted) and
judged against the silhouette's own strides: a step's double support is where the feet are
furthest apart (the silhouette's width across its lowest eighth, at a local maximum), and the leg
in front (``hip_l − hip_r``'s sign) must alternate from one such frame to the next. A *flip* is
two in a row with the same leg in front. Also printed: the knees' autocorrelation at the stride
(two steps, from the silhouette), their range, and the share of frames initialized again.

    python benchmarks/weizmann_strides.py [--data ../shared/data] [--lag 25]

Needs scipy (the test extra) for the MAT-file's struct.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import scipy.io

import gaitrs
import gaitrs.identity
from gaitrs.edges import edge_map


def walks(path: Path) -> dict[str, list[np.ndarray]]:
    """Each walk's silhouettes, uint8 0/255."""
    masks = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)["original_masks"]
    return {name: [np.ascontiguousarray(getattr(masks, name)[:, :, i] * 255) for i in range(getattr(masks, name).shape[2])]
            for name in masks._fieldnames if "walk" in name}


def spread(mask: np.ndarray) -> int:
    """How far apart the feet are: the silhouette's width across its lowest eighth, pixels."""
    rows = np.flatnonzero(mask.any(axis=1))
    band = mask[rows[-1] - max(2, (rows[-1] - rows[0]) // 8) : rows[-1] + 1]
    cols = np.flatnonzero(band.any(axis=0))
    return int(cols[-1] - cols[0])


def double_supports(spreads: np.ndarray, apart: int = 5) -> list[int]:
    """Frames of the steps' double support: local maxima of the feet's spread (smoothed over 3
    frames) above its 60th percentile, at least ``apart`` frames from the one before."""
    smooth = np.convolve(spreads, np.ones(3) / 3, "same")
    high = np.percentile(smooth, 60)
    out: list[int] = []
    for i in range(2, len(smooth) - 2):
        if smooth[i] == smooth[i - 2 : i + 3].max() and smooth[i] > high and (not out or i - out[-1] >= apart):
            out.append(i)
    return out


def autocorrelation(curve: np.ndarray, lag: int) -> float:
    """``curve``'s autocorrelation at ``lag`` frames."""
    centred = curve - curve.mean()
    return float(centred[:-lag] @ centred[lag:] / (centred @ centred))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=Path(__file__).resolve().parents[1] / ".." / "shared" / "data")
    parser.add_argument("--lag", type=int, default=gaitrs.identity.LAG, help="the limbs' labelling lag (0: as fitted)")
    arguments = parser.parse_args()
    flips = pairs = 0
    for name, masks in walks(arguments.data / "silhouettes" / "weizmann_masks.mat").items():
        tracker = gaitrs.Tracker()
        tracked = list(tracker.track([(mask, edge_map(mask)) for mask in masks], lag=arguments.lag))
        steps = double_supports(np.array([spread(mask) for mask in masks]))
        ahead = [np.sign(tracked[i].pose.hip_l - tracked[i].pose.hip_r) for i in steps if tracked[i].pose is not None]
        flipped = sum(a == b for a, b in zip(ahead, ahead[1:]))
        flips, pairs = flips + flipped, pairs + len(ahead) - 1
        stride = int(round(2 * np.median(np.diff(steps)))) if len(steps) > 1 else 0
        knees = [np.array([getattr(t.pose, f"knee_{side}") for t in tracked if t.pose is not None]) for side in "lr"]
        periodic = [autocorrelation(knee, stride) for knee in knees] if 0 < stride < len(knees[0]) else [float("nan")] * 2
        again = np.mean([t.status in ("initialized", "recovered") for t in tracked])
        print(f"{name:12} {len(masks):3} frames, model {tracker.model.stature:.0f} px, "
              f"facing {tracked[len(tracked) // 2].direction:+d}, steps {len(steps)}, flips {flipped} of {len(ahead) - 1}, "
              f"stride {stride} frames, knee autocorrelation {periodic[0]:.2f} / {periodic[1]:.2f}, "
              f"knee {min(k.min() for k in knees):.0f}…{max(k.max() for k in knees):.0f}°, initialized again {again:.0%}")
    print(f"\nflips: {flips} of {pairs} consecutive steps ({flips / pairs:.0%}; 50 % is chance)")


if __name__ == "__main__":
    main()
