#!/usr/bin/env python3
"""Cluster the shipped real gait cycles into the tracker's six key poses (Ning et al. 2004, §5.3).

``shared/method.md`` §5: "six key poses = k-means (k = 6) over the poses of real walking cycles".
Reads ``python/gaitrs/data/gait_cycles.json`` (the mean cycles of real walkers derived by
``tools/derive_gait_cycles.py``) and writes

* ``python/gaitrs/data/key_poses.json``: the six key poses, ordered by phase, each with its ten
  contract angles (method.md §7), the phase interval and mean phase it covers, its cluster size
  and per-joint RMS spread, and a header naming the sources, the method, the seed and this
  command, and
* ``docs/figures/key_poses.png``: the six poses as stick figures over the right knee curves with
  each cluster's phase interval shaded (compare the paper's Fig. 9).

Training data. Every shipped cycle is sampled at ``PHASES_PER_CYCLE`` evenly spaced phases over
one whole cycle. Each cycle also enters mirrored: the pose at phase ``p`` with left and right
exchanged is the pose at phase ``p + 0.5``, so the training set is exactly left/right symmetric
and a subject's own asymmetry does not pull the key poses to one side. (Sources that carry only
one side already have this symmetry; for them the mirror copy is the same data.) Weights: every
primary recording counts once. The four Schwartz (2008) children's curves share one file and one
study at four speeds, so they share one source's weight (a quarter each) rather than making half
of the data; they stay in because slow and very fast walking are walking the tracker will meet.

Clustering. Weighted k-means (Lloyd's algorithm) on the ten angles in degrees (Euclidean, so the
legs, which swing more, count more than the arms), k-means++ seeding from a fixed seed, several
restarts, the lowest inertia kept. The clusters' phase intervals come from the majority cluster
of each sampled phase, checked to be one contiguous arc per cluster that together tile the cycle.

Usage: ``python3 tools/cluster_key_poses.py`` (numpy; matplotlib for the figure).
``--check`` recomputes and fails if the shipped JSON differs; ``--no-figure`` skips the figure.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
IN_JSON = REPO / "python" / "gaitrs" / "data" / "gait_cycles.json"
OUT_JSON = REPO / "python" / "gaitrs" / "data" / "key_poses.json"
OUT_FIGURE = REPO / "docs" / "figures" / "key_poses.png"
COMMAND = "python3 tools/cluster_key_poses.py"

JOINT_NAMES = ("hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r",
               "shoulder_l", "elbow_l", "shoulder_r", "elbow_r")
# Column permutation exchanging left and right (the mirror of a pose).
MIRROR = tuple(JOINT_NAMES.index(n.replace("_l", "_x").replace("_r", "_l").replace("_x", "_r"))
               for n in JOINT_NAMES)
K = 6
SEED = 2004
RESTARTS = 20
MAX_ITERATIONS = 300
PHASES_PER_CYCLE = 100
DIGITS = 2


@dataclass
class TrainingSet:
    """The poses clustered: one row per (source, mirrored or not, phase)."""

    poses: np.ndarray  # (n, 10) degrees, contract order
    phases: np.ndarray  # (n,) in [0, 1)
    weights: np.ndarray  # (n,) summing to 1
    source: np.ndarray  # (n,) index into the gait cycles' sources
    mirrored: np.ndarray  # (n,) True for the mirror copies


@dataclass
class Clustering:
    """A k-means result: centres, each sample's cluster and the weighted inertia."""

    centres: np.ndarray  # (k, 10)
    labels: np.ndarray  # (n,)
    inertia: float  # weighted mean squared distance to the own centre, deg²


def fourier_angles(entry: dict, phase: np.ndarray) -> np.ndarray:
    """A gait_cycles.json source's ten angles at ``phase``: shape ``phase.shape + (10,)``."""
    coef = [entry["coefficients"][j] for j in JOINT_NAMES]
    a0 = np.array([c["a0"] for c in coef])
    a, b = np.array([c["a"] for c in coef]).T, np.array([c["b"] for c in coef]).T
    arg = 2.0 * np.pi * np.asarray(phase, dtype=float)[..., None] * np.arange(1, len(a) + 1)
    return a0 + np.cos(arg) @ a + np.sin(arg) @ b


def mirror(poses: np.ndarray) -> np.ndarray:
    """The same poses with left and right exchanged (columns in contract order)."""
    return np.asarray(poses)[..., list(MIRROR)]


def source_weights(sources: list[dict]) -> np.ndarray:
    """Each source's weight: every primary recording (first file) counts once in total."""
    primary = [s["files"][0]["path"] for s in sources]
    return np.array([1.0 / primary.count(p) for p in primary]) / len(set(primary))


def training_set(doc: dict, phases_per_cycle: int = PHASES_PER_CYCLE) -> TrainingSet:
    """Every source sampled over a whole cycle, plus its mirror half a cycle on, weighted."""
    sources = doc["sources"]
    phase = np.arange(phases_per_cycle) / phases_per_cycle
    poses, phases, weights, index, mirrored = [], [], [], [], []
    for i, (entry, w) in enumerate(zip(sources, source_weights(sources))):
        angles = fourier_angles(entry, phase)
        for block, ph, m in ((angles, phase, False), (mirror(angles), (phase + 0.5) % 1.0, True)):
            poses.append(block)
            phases.append(ph)
            weights.append(np.full(phases_per_cycle, w / (2 * phases_per_cycle)))
            index.append(np.full(phases_per_cycle, i))
            mirrored.append(np.full(phases_per_cycle, m))
    return TrainingSet(*(np.concatenate(c) for c in (poses, phases, weights, index, mirrored)))


def squared_distances(x: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """(n, k) squared Euclidean distances between rows of ``x`` and ``centres``."""
    return ((x[:, None, :] - centres[None, :, :]) ** 2).sum(axis=2)


def kmeans_pp(x: np.ndarray, w: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """k-means++ seeding (Arthur & Vassilvitskii 2007), samples drawn by weight × D²."""
    centres = [x[rng.choice(len(x), p=w / w.sum())]]
    for _ in range(1, k):
        d2 = squared_distances(x, np.array(centres)).min(axis=1) * w
        centres.append(x[rng.choice(len(x), p=d2 / d2.sum())])
    return np.array(centres)


def lloyd(x: np.ndarray, w: np.ndarray, centres: np.ndarray) -> Clustering:
    """Weighted Lloyd iterations from ``centres`` until the assignment no longer changes."""
    labels = np.full(len(x), -1)
    for _ in range(MAX_ITERATIONS):
        new = squared_distances(x, centres).argmin(axis=1)
        if np.array_equal(new, labels):
            break
        labels = new
        for j in range(len(centres)):
            member = labels == j
            if member.any():  # an emptied cluster keeps its centre and may win points back
                centres[j] = np.average(x[member], axis=0, weights=w[member])
    d2 = squared_distances(x, centres)[np.arange(len(x)), labels]
    return Clustering(centres, labels, float(np.dot(w, d2) / w.sum()))


def kmeans(x: np.ndarray, w: np.ndarray, k: int = K, seed: int = SEED,
           restarts: int = RESTARTS) -> Clustering:
    """Weighted k-means: ``restarts`` k-means++ seedings from one generator, lowest inertia."""
    rng = np.random.default_rng(seed)
    best = None
    for _ in range(restarts):
        result = lloyd(x, w, kmeans_pp(x, w, k, rng))
        if best is None or result.inertia < best.inertia - 1e-9:
            best = result
    return best


def circular_mean(phases: np.ndarray, weights: np.ndarray) -> float:
    """Weighted mean of phases on the unit circle, in [0, 1)."""
    angle = 2.0 * np.pi * phases
    mean = np.arctan2(np.dot(weights, np.sin(angle)), np.dot(weights, np.cos(angle)))
    return float((mean / (2.0 * np.pi)) % 1.0)


def order_by_phase(data: TrainingSet, result: Clustering) -> Clustering:
    """The same clustering with clusters renumbered by their members' mean phase."""
    means = [circular_mean(data.phases[result.labels == j], data.weights[result.labels == j])
             for j in range(len(result.centres))]
    order = np.argsort(means)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return Clustering(result.centres[order], rank[result.labels], result.inertia)


def phase_bins(data: TrainingSet, phases_per_cycle: int = PHASES_PER_CYCLE) -> np.ndarray:
    """Each sample's phase as an integer bin ``0 … phases_per_cycle − 1``."""
    return np.rint(data.phases * phases_per_cycle).astype(int) % phases_per_cycle


def phase_majority(data: TrainingSet, labels: np.ndarray, k: int,
                   phases_per_cycle: int = PHASES_PER_CYCLE) -> np.ndarray:
    """For each sampled phase, the cluster holding the most weight of the samples there."""
    bins = phase_bins(data, phases_per_cycle)
    votes = np.zeros((phases_per_cycle, k))
    np.add.at(votes, (bins, labels), data.weights)
    return votes.argmax(axis=1)


def phase_ranges(majority: np.ndarray, k: int) -> list[tuple[float, float]]:
    """Each cluster's phase interval ``[start, end)`` from the per-phase majority.

    ``end`` may exceed 1 where the interval wraps through phase 0. Raises ``ValueError`` unless
    every cluster is one contiguous arc (so the arcs tile the cycle).
    """
    n = len(majority)
    ranges = []
    for j in range(k):
        starts = [i for i in range(n) if majority[i] == j and majority[i - 1] != j]
        if len(starts) != 1:
            raise ValueError(f"cluster {j} covers {len(starts)} phase intervals, not one")
        length = int((majority == j).sum())
        ranges.append((starts[0] / n, (starts[0] + length) / n))
    return ranges


def rms(x: np.ndarray, axis: int = -1) -> np.ndarray:
    """Root mean square along ``axis``."""
    return np.sqrt(np.mean(np.square(x), axis=axis))


def coverage(doc: dict, centres: np.ndarray, samples: int = 1000) -> dict[str, float]:
    """Per source, the largest RMS distance (deg) from any phase's pose to its nearest centre."""
    phase = np.arange(samples) / samples
    out = {}
    for entry in doc["sources"]:
        d2 = squared_distances(fourier_angles(entry, phase), centres).min(axis=1)
        out[entry["name"]] = float(np.sqrt(d2.max() / len(JOINT_NAMES)))
    return out


def key_pose_entries(data: TrainingSet, result: Clustering,
                     ranges: list[tuple[float, float]]) -> list[dict]:
    """The JSON entries of the key poses (clusters already ordered by phase)."""
    entries = []
    mirrored = mirror(result.centres)
    for j, centre in enumerate(result.centres):
        member = result.labels == j
        spread = np.sqrt(np.average((data.poses[member] - centre) ** 2, axis=0,
                                    weights=data.weights[member]))
        to_mirror = rms(mirrored[j] - result.centres, axis=1)
        entries.append({
            "name": f"key{j}",
            "angles": {n: round(float(a), DIGITS) for n, a in zip(JOINT_NAMES, centre)},
            "phase": round(circular_mean(data.phases[member], data.weights[member]), 3),
            "phase_range": [round(r, 3) for r in ranges[j]],
            "size": int(member.sum()),
            "weight": round(float(data.weights[member].sum()), 4),
            "spread_rms_deg": {n: round(float(s), DIGITS) for n, s in zip(JOINT_NAMES, spread)},
            "mirror": f"key{int(to_mirror.argmin())}",
            "mirror_rms_deg": round(float(to_mirror.min()), DIGITS),
        })
    return entries


def source_header(doc: dict) -> list[dict]:
    """The gait cycles clustered: names, descriptions, files with their terms, and weights."""
    return [{"name": s["name"], "description": s["description"], "files": s["files"],
             "weight": round(float(w), 4)}
            for s, w in zip(doc["sources"], source_weights(doc["sources"]))]


def cycle_agreement(data: TrainingSet, result: Clustering, majority: np.ndarray,
                    names: list[str]) -> dict[str, float]:
    """Per source, the share of its samples in the majority cluster of their phase.

    Raises ``ValueError`` unless every cycle (and its mirror) passes through the k clusters in
    phase order, each once: k contiguous runs in the order 0, 1, …, k − 1 (cyclically).
    """
    k, bins = len(result.centres), phase_bins(data)
    out = {}
    for i, name in enumerate(names):
        member = data.source == i
        for mirrored in (False, True):
            rows = np.flatnonzero(member & (data.mirrored == mirrored))
            labels = result.labels[rows][np.argsort(bins[rows])]
            runs = labels[labels != np.roll(labels, 1)]
            if len(runs) != k or np.any((np.diff(runs) % k) != 1):
                raise ValueError(f"{name}{' mirrored' if mirrored else ''} visits the clusters "
                                 f"as {runs.tolist()}, not once each in phase order")
        out[name] = float(np.mean(result.labels[member] == majority[bins[member]]))
    return out


def method_header(result: Clustering) -> dict:
    """How the key poses were computed, with the numbers needed to repeat it."""
    return {
        "algorithm": "weighted k-means (Lloyd) on the ten angles in degrees, Euclidean; "
                     "k-means++ seeding from numpy.random.default_rng(seed), one generator for "
                     "all restarts; the restart with the lowest inertia is kept",
        "k": K, "seed": SEED, "restarts": RESTARTS,
        "samples": f"each gait cycle at {PHASES_PER_CYCLE} phases i/{PHASES_PER_CYCLE} over one "
                   "whole cycle, plus its mirror (left and right exchanged) at phase + 0.5",
        "weights": "every primary recording (a source's first file) counts once; sources "
                   "sharing one (the four Schwartz 2008 speeds) share its weight",
        "phase_range": "[start, end) from the majority cluster at each sampled phase; end > 1 "
                       "means the interval wraps through phase 0",
        "phase": "weighted circular mean of the cluster members' phases",
        "size": "number of samples in the cluster (mirrored samples included); weight: their "
                "share of the total weight",
        "spread_rms_deg": "weighted RMS of the members' deviation from the key pose, per joint",
        "mirror": "the key pose nearest (RMS over the ten angles) to this one mirrored",
        "inertia_deg2": round(result.inertia, 3),
    }


def compute(doc: dict) -> dict:
    """The key poses document for a gait_cycles.json document."""
    data = training_set(doc)
    result = order_by_phase(data, kmeans(data.poses, data.weights))
    majority = phase_majority(data, result.labels, K)
    ranges = phase_ranges(majority, K)
    names = [entry["name"] for entry in doc["sources"]]
    agreement = cycle_agreement(data, result, majority, names)
    return {
        "format": "gaitrs-key-poses/1",
        "about": "Six key poses for initializing the tracker (Ning et al. 2004, Sec. 5.3; "
                 "shared/method.md section 5): k-means over the poses of the shipped real gait "
                 "cycles (gait_cycles.json), ordered by phase.",
        "command": COMMAND,
        "joints": list(JOINT_NAMES),
        "angles": doc["angles"],
        "phase": doc["phase"],
        "method": method_header(result),
        "sources": source_header(doc),
        "coverage_rms_deg": {n: round(d, DIGITS) for n, d in coverage(doc, result.centres).items()},
        "coverage": "per gait cycle, the largest RMS distance (deg, over the ten angles) from its "
                    "pose at any of 1000 phases to the nearest key pose",
        "phase_agreement": {n: round(a, 3) for n, a in agreement.items()},
        "phase_agreement_about": "per gait cycle, the share of its samples (both sides) in the "
                                 "key pose whose phase_range holds their phase; every cycle "
                                 "passes through the six key poses once each, in order",
        "key_poses": key_pose_entries(data, result, ranges),
    }


def render(doc: dict) -> str:
    """The JSON text as written: indented, number lists on one line."""
    text = json.dumps(doc, indent=1, ensure_ascii=False)
    return re.sub(r"\[\s+([-0-9.eE,\s]+?)\s+\]",
                  lambda m: "[" + " ".join(m.group(1).split()) + "]", text) + "\n"


# ---- figure -------------------------------------------------------------------------------

SEGMENT = {"thigh": 0.245, "shank": 0.246, "foot": 0.152, "upper_arm": 0.186, "forearm": 0.146}
ANKLE_HEIGHT, HEEL_BEHIND_ANKLE = 0.039, 0.035
SHOULDER_ABOVE_HIP, NECK, HEAD_RADIUS = 0.288, 0.052, 0.065


def direction(phi_deg: float) -> np.ndarray:
    """Unit vector of a segment at ``phi`` from straight down, + forward (x forward, y up)."""
    phi = np.radians(phi_deg)
    return np.array([np.sin(phi), -np.cos(phi)])


def limb_points(angles: dict, side: str) -> dict[str, np.ndarray]:
    """2-D joint positions of one side, hip at the origin, from the contract angles."""
    hip, knee, ankle = (angles[f"{j}_{side}"] for j in ("hip", "knee", "ankle"))
    phi_thigh, phi_shank = hip, hip - knee
    phi_foot = ankle + phi_shank + 90.0
    p = {"hip": np.zeros(2)}
    p["knee"] = p["hip"] + SEGMENT["thigh"] * direction(phi_thigh)
    p["ankle"] = p["knee"] + SEGMENT["shank"] * direction(phi_shank)
    axis = direction(phi_foot)  # heel -> toe
    up = np.array([-axis[1], axis[0]])  # axis turned +90 deg: up for a flat foot
    p["heel"] = p["ankle"] - ANKLE_HEIGHT * up - HEEL_BEHIND_ANKLE * axis
    p["toe"] = p["heel"] + SEGMENT["foot"] * axis
    shoulder, elbow = angles[f"shoulder_{side}"], angles[f"elbow_{side}"]
    p["shoulder"] = np.array([0.0, SHOULDER_ABOVE_HIP])
    p["elbow"] = p["shoulder"] + SEGMENT["upper_arm"] * direction(shoulder)
    p["wrist"] = p["elbow"] + SEGMENT["forearm"] * direction(shoulder + elbow)
    return p


def draw_stick_figure(ax, angles: dict, x0: float) -> None:
    """One pose facing right, the floor at y = 0: near (right) side dark, far (left) light."""
    from matplotlib.patches import Circle

    sides = {s: limb_points(angles, s) for s in ("l", "r")}
    floor = min(min(p["heel"][1], p["toe"][1]) for p in sides.values())
    lift = np.array([x0, -floor])
    chains = (("hip", "knee", "ankle", "heel", "toe"), ("shoulder", "elbow", "wrist"))
    for side, colour, lw, z in (("l", "0.72", 3.0, 1), ("r", "0.1", 3.0, 3)):
        for chain in chains:
            xy = np.array([sides[side][n] for n in chain]) + lift
            ax.plot(xy[:, 0], xy[:, 1], color=colour, lw=lw, solid_capstyle="round", zorder=z)
    neck_top = np.array([0.0, SHOULDER_ABOVE_HIP + NECK]) + lift
    ax.plot([lift[0], neck_top[0]], [lift[1], neck_top[1]], color="0.35", lw=4, zorder=2)
    ax.add_patch(Circle(tuple(neck_top + [0.0, HEAD_RADIUS]), HEAD_RADIUS, color="0.35", zorder=2))


def plot_key_poses(key_doc: dict, cycles_doc: dict, path: Path = OUT_FIGURE) -> None:
    """Figure: the six key poses as stick figures, and the knee_r curves with their intervals."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    poses = key_doc["key_poses"]
    colours = plt.get_cmap("tab10")(np.arange(len(poses)))
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(12, 8.5),
                                      gridspec_kw={"height_ratios": [1.15, 1]})
    spacing = 0.55
    for j, pose in enumerate(poses):
        draw_stick_figure(top, pose["angles"], j * spacing)
        lo, hi = pose["phase_range"]
        top.text(j * spacing, -0.09, f"{pose['name']}\nphase {pose['phase']:.2f}\n"
                 f"[{lo:.2f}, {hi % 1:.2f})", ha="center", va="top", fontsize=9,
                 color=colours[j])
    top.axhline(0, color="0.6", lw=0.8)
    top.set_xlim(-0.35, (len(poses) - 1) * spacing + 0.35)
    top.set_ylim(-0.25, 1.02)
    top.set_aspect("equal")
    top.axis("off")
    top.set_title("Six key poses (k-means, k = 6, over real walking cycles), facing right; "
                  "right (near) side dark, left (far) side light", fontsize=10)

    phase = np.linspace(0.0, 1.0, 401)
    for entry in cycles_doc["sources"]:
        bottom.plot(phase, fourier_angles(entry, phase)[:, JOINT_NAMES.index("knee_r")],
                    lw=1.0, label=entry["name"])
    for j, pose in enumerate(poses):
        lo, hi = pose["phase_range"]
        for a, b in ((lo, min(hi, 1.0)), (0.0, hi - 1.0)):
            if b > a:
                bottom.axvspan(a, b, color=colours[j], alpha=0.15, lw=0)
        bottom.plot(pose["phase"], pose["angles"]["knee_r"], "o", color=colours[j], ms=8,
                    mec="k", zorder=5)
        mid = (lo + hi) / 2 % 1.0
        bottom.text(mid, 80, pose["name"], ha="center", fontsize=9, color=colours[j])
    bottom.set_xlim(0, 1)
    bottom.set_ylim(-8, 86)
    bottom.set_xlabel("phase (0 = right initial contact)")
    bottom.set_ylabel("knee_r (deg, flexion +)")
    bottom.grid(alpha=0.3)
    bottom.legend(fontsize=7, ncol=4, loc="upper left", bbox_to_anchor=(0.0, 0.9))
    bottom.set_title("Right knee of every gait cycle; shaded: each key pose's phase interval, "
                     "dots: the key pose at its mean phase", fontsize=10)
    fig.text(0.5, 0.005, f"Generated by {COMMAND} from python/gaitrs/data/gait_cycles.json; "
             "see python/gaitrs/data/key_poses.json.", ha="center", fontsize=7)
    fig.tight_layout(rect=(0, 0.015, 1, 1))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    """Compute the key poses, write (or check) the JSON, draw the figure, print a summary."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="fail if the shipped key_poses.json differs from a recomputation")
    parser.add_argument("--no-figure", action="store_true", help="do not draw the figure")
    args = parser.parse_args(argv)
    cycles = json.loads(IN_JSON.read_text("utf-8"))
    doc = compute(cycles)
    text = render(doc)
    if args.check:
        same = OUT_JSON.exists() and OUT_JSON.read_text("utf-8") == text
        print(f"{OUT_JSON.relative_to(REPO)} {'is up to date' if same else 'DIFFERS'}")
        return 0 if same else 1
    OUT_JSON.write_text(text, encoding="utf-8")
    if not args.no_figure:
        plot_key_poses(doc, cycles)
    for pose in doc["key_poses"]:
        angles = " ".join(f"{a:6.1f}" for a in pose["angles"].values())
        print(f"{pose['name']} phase {pose['phase']:.3f} range {pose['phase_range']} "
              f"mirror {pose['mirror']} ({pose['mirror_rms_deg']:.1f}) | {angles}")
    print("coverage (max RMS deg to nearest key pose):", doc["coverage_rms_deg"])
    print(f"wrote {OUT_JSON.relative_to(REPO)}"
          + ("" if args.no_figure else f" and {OUT_FIGURE.relative_to(REPO)}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
