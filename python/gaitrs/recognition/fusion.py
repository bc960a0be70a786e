"""Score-level fusion of distance matrices (static and dynamic features, the paper's ref. [34]).

Each matrix is z-normalized over the pairs of distinct sequences (minus their mean, divided by
their standard deviation), which puts distances in degrees and distances in standard deviations
of stature on one scale; the fused distance is the weighted mean of the normalized ones (the sum
rule). The statistics come from the whole set being evaluated, as the paper's leave-one-out does
with its other choices.

A weight may differ from pair to pair: :func:`reliability` rates each sequence by how near its
nearest neighbour lies, so that a sequence the tracker lost (its angle curves far from every
other sequence's, its own subject's included) weighs its dynamic distances less and is judged
by the other features; no label is used.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["FUSIONS", "fuse", "pair_reliability", "reliability", "z_normalize"]

FUSIONS = ("reliability", "sum")
"""Fusion rules: the dynamic distances weighted by the pair's :func:`pair_reliability`, or the
plain sum rule."""


def z_normalize(distances: np.ndarray) -> np.ndarray:
    """``distances`` (n × n) minus the mean of its off-diagonal entries, divided by their
    standard deviation (by 1 where that is 0)."""
    distances = np.asarray(distances, float)
    n = distances.shape[0]
    if distances.shape != (n, n) or n < 2 or not np.all(np.isfinite(distances)):
        raise InvalidInputError(f"distances must be a finite n × n matrix with n ≥ 2; got shape {distances.shape}")
    pairs = distances[~np.eye(n, dtype=bool)]
    spread = pairs.std()
    return (distances - pairs.mean()) / (spread if spread > 0 else 1.0)


def reliability(distances: np.ndarray) -> np.ndarray:
    """Each sequence's reliability in [0, 1] from a distance matrix (n × n): 1 where its nearest
    other sequence lies no farther than the median of all sequences' nearest distances, else
    that median over its own nearest distance."""
    distances = np.asarray(distances, float)
    n = distances.shape[0]
    if distances.shape != (n, n) or n < 2 or not np.all(np.isfinite(distances)):
        raise InvalidInputError(f"distances must be a finite n × n matrix with n ≥ 2; got shape {distances.shape}")
    nearest = np.where(np.eye(n, dtype=bool), np.inf, distances).min(axis=1)
    typical = np.median(nearest)
    return np.where(nearest <= typical, 1.0, typical / np.where(nearest > 0, nearest, 1.0))


def pair_reliability(distances: np.ndarray) -> np.ndarray:
    """The n × n weights of a pair: the smaller of its two sequences' :func:`reliability`."""
    each = reliability(distances)
    return np.minimum.outer(each, each)


def fuse(matrices: Sequence[np.ndarray], weights: Sequence[float | np.ndarray] | None = None) -> np.ndarray:
    """The weighted mean of the z-normalized ``matrices`` (equal weights by default); a weight is
    a number or an n × n matrix of one weight per pair."""
    weights = [1.0] * len(matrices) if weights is None else list(weights)
    if not matrices or len(weights) != len(matrices):
        raise InvalidInputError("fusion needs one or more matrices and as many weights")
    weights = [np.broadcast_to(np.asarray(w, float), np.shape(matrices[0])) for w in weights]
    total = sum(weights)
    if min(float(w.min()) for w in weights) < 0 or not np.all(total > 0):
        raise InvalidInputError("fusion weights must be non-negative and, for each pair, not all 0")
    return sum(w * z_normalize(m) for w, m in zip(weights, matrices)) / total
