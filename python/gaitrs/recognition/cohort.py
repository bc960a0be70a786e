"""Cohort normalization of a distance matrix (Z-norm, as in speaker and face verification:
Auckenthaler, Carey & Lloyd-Thomas, *Score normalization for text-independent speaker
verification systems*, Digital Signal Processing 10, 2000).

A sequence tracked worse than others lies far from everything, its own subject included; one
tracked well lies near everything. A single threshold then rejects the first's genuine pairs and
accepts impostors of the second, which costs verification (the EER) more than identification.
Cohort normalization measures each distance against the other distances of the same sequence:
for the pair (i, j), ``z_i = (d(i, j) − mean_i) / sd_i`` where the mean and standard deviation
are those of i's distances to every sequence but i and j (the cohort), and likewise ``z_j``; the
normalized distance is ``(z_i + z_j) / 2``, symmetric, with no label used and the pair itself
kept out of both cohorts. Where a cohort's distances are all equal its spread is taken as 1.
"""

from __future__ import annotations

import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["NORMALIZATIONS", "cohort_normalize"]

NORMALIZATIONS = ("cohort", "none")
"""How distance matrices are normalized before evaluation and fusion."""


def cohort_normalize(distances: np.ndarray) -> np.ndarray:
    """``distances`` (n × n, symmetric, n ≥ 3) cohort-normalized as the module says; the
    diagonal is 0."""
    distances = np.asarray(distances, float)
    n = distances.shape[0]
    if distances.shape != (n, n) or n < 3 or not np.all(np.isfinite(distances)):
        raise InvalidInputError(f"cohort normalization needs a finite n × n matrix with n ≥ 3; "
                                f"got shape {distances.shape}")
    off = np.where(np.eye(n, dtype=bool), 0.0, distances)
    cohort = n - 2
    mean = (off.sum(axis=1)[:, None] - off) / cohort  # mean[i, j]: i's cohort mean without j
    square = ((off**2).sum(axis=1)[:, None] - off**2) / cohort
    spread = np.sqrt(np.maximum(square - mean**2, 0.0))
    # the one-pass variance loses about 1e-8 of the RMS to rounding: below 1e-6 of it, all equal
    z = (off - mean) / np.where(spread > 1e-6 * np.sqrt(square), spread, 1.0)
    normalized = (z + z.T) / 2
    np.fill_diagonal(normalized, 0.0)
    return normalized
