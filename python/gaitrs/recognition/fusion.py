"""Score-level fusion of distance matrices (static and dynamic features, the paper's ref. [34]).

Each matrix is z-normalized over the pairs of distinct sequences (minus their mean, divided by
their standard deviation), which puts distances in degrees and distances in standard deviations
of stature on one scale; the fused distance is the weighted mean of the normalized ones (the sum
rule). The statistics come from the whole set being evaluated, as the paper's leave-one-out does
with its other choices.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["fuse", "z_normalize"]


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


def fuse(matrices: Sequence[np.ndarray], weights: Sequence[float] | None = None) -> np.ndarray:
    """The weighted mean of the z-normalized ``matrices`` (equal weights by default)."""
    weights = [1.0] * len(matrices) if weights is None else list(weights)
    if not matrices or len(weights) != len(matrices) or min(weights) < 0 or sum(weights) <= 0:
        raise InvalidInputError("fusion needs one or more matrices and as many non-negative weights, not all 0")
    return sum(w * z_normalize(m) for w, m in zip(weights, matrices)) / sum(weights)
