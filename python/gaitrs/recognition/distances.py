"""Distances between gait features, as matrices over a set of sequences.

Dynamic features are mean cycles (samples × joints, degrees). :func:`euclidean` is the paper's
Euclidean distance divided by √(samples × joints), so it reads as an RMS angle difference in
degrees (the same ranking as the plain Euclidean distance). :func:`shift_tolerant` tolerates small
timing differences: the smallest of those distances over circular shifts of one cycle by up to
``max_shift`` samples, every joint shifted together. Static features (stature, build) have
different units: :func:`static_distances` divides each by its standard deviation over the set
before taking the Euclidean distance.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["DEFAULT_MAX_SHIFT", "euclidean", "pairwise", "shift_tolerant", "static_distances"]

DEFAULT_MAX_SHIFT = 3
"""Circular shifts tried by :func:`shift_tolerant`, each way: 3 of 64 samples, ±5 % of a cycle
(about one frame of a 1.1 s cycle at 25 frames/s)."""


def euclidean(a: np.ndarray, b: np.ndarray) -> float:
    """RMS difference of two equally shaped features: Euclidean distance / √size."""
    return float(np.sqrt(np.mean((np.asarray(a, float) - np.asarray(b, float)) ** 2)))


def shift_tolerant(a: np.ndarray, b: np.ndarray, max_shift: int = DEFAULT_MAX_SHIFT) -> float:
    """The smallest :func:`euclidean` distance between cycle ``a`` and cycle ``b`` circularly
    shifted along its first (phase) axis by −``max_shift`` … ``max_shift`` samples."""
    return min(euclidean(a, np.roll(b, shift, axis=0)) for shift in range(-max_shift, max_shift + 1))


def _euclidean_matrix(features: np.ndarray) -> np.ndarray:
    """All :func:`euclidean` distances, a row at a time from the differences themselves (not
    from a Gram matrix, whose rounding leaves equal features 1e-7 apart instead of tied at 0)."""
    flat = features.reshape(features.shape[0], -1)
    return np.array([np.sqrt(np.mean((flat - row) ** 2, axis=1)) for row in flat])


def pairwise(features: np.ndarray, distance: Callable[[np.ndarray, np.ndarray], float] = euclidean) -> np.ndarray:
    """The symmetric n × n matrix of ``distance`` between the n features (first axis); the
    Euclidean one is computed a row of pairs at a time."""
    features = np.asarray(features, float)
    if features.ndim < 2 or not np.all(np.isfinite(features)):
        raise InvalidInputError(f"features must be a finite array with one row per sequence; got shape {features.shape}")
    if distance is euclidean:
        return _euclidean_matrix(features)
    n = features.shape[0]
    matrix = np.zeros((n, n))
    for i in range(n):
        for j in range(i + 1, n):
            matrix[i, j] = matrix[j, i] = distance(features[i], features[j])
    return matrix


def static_distances(static: np.ndarray) -> np.ndarray:
    """Euclidean distances between static feature rows (n × features), each feature divided by
    its standard deviation over the n rows (left as is where that is 0)."""
    static = np.asarray(static, float)
    if static.ndim != 2 or not np.all(np.isfinite(static)):
        raise InvalidInputError(f"static features must be a finite n × features array; got shape {static.shape}")
    spread = static.std(axis=0)
    scaled = static / np.where(spread > 0, spread, 1.0)
    return np.sqrt(((scaled[:, None, :] - scaled[None, :, :]) ** 2).sum(axis=2))
