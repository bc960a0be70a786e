"""Identification (leave-one-out nearest neighbour, CMC) and verification (ROC, EER) from a
matrix of distances between labelled sequences, as in the paper's Sec. 6.4.

Identification: each sequence in turn is the probe and all the others the gallery; a subject's
distance to the probe is that of its nearest gallery sequence, and the probe's rank is 1 plus the
number of other subjects at that distance or nearer (ties count against the probe). The CMC at
rank r is the fraction of probes ranked r or better; rank-1 is the correct recognition rate of
nearest-neighbour classification. A probe whose subject has no other sequence is not counted.

Verification: every pair of distinct sequences is a genuine pair (same subject) or an impostor
pair; accepting pairs at distance ≤ t gives the false accept rate FAR(t) (impostors accepted) and
the false reject rate FRR(t) (genuine pairs rejected). The EER is where the ROC's staircase of
(FAR, FRR) points, joined by straight lines, crosses FAR = FRR.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["Roc", "Scores", "cmc", "equal_error_rate", "evaluate", "genuine_impostor", "probe_ranks", "roc"]


def _check(distances: np.ndarray, labels: Sequence[object]) -> np.ndarray:
    distances = np.asarray(distances, float)
    n = len(labels)
    if distances.shape != (n, n):
        raise InvalidInputError(f"distances must be {n} × {n} for {n} labels; got shape {distances.shape}")
    if not np.all(np.isfinite(distances)):
        raise InvalidInputError("distances must be finite")
    return distances


def probe_ranks(distances: np.ndarray, labels: Sequence[object]) -> np.ndarray:
    """Each countable probe's rank (1 = its own subject nearest), leave-one-out over subjects."""
    distances = _check(distances, labels)
    subjects = {label: code for code, label in enumerate(dict.fromkeys(labels))}
    codes = np.array([subjects[label] for label in labels], dtype=int)
    gallery = distances + np.diag(np.full(len(labels), np.inf))  # a probe is not its own gallery
    # nearest[p, s]: the distance from probe p to subject s's nearest gallery sequence
    nearest = np.stack([gallery[:, codes == s].min(axis=1) for s in range(len(subjects))], axis=1)
    own = nearest[np.arange(len(labels)), codes]
    others = np.sum(nearest <= own[:, None], axis=1) - 1  # the own subject counted once by <=
    countable = np.isfinite(own)
    return (1 + others[countable]).astype(int)


def cmc(distances: np.ndarray, labels: Sequence[object], max_rank: int | None = None) -> np.ndarray:
    """Cumulative match characteristic: element r − 1 is the fraction of probes ranked ≤ r, for
    r = 1 … ``max_rank`` (default: the number of subjects)."""
    return _cmc(probe_ranks(distances, labels), max_rank if max_rank is not None else len(set(labels)))


def _cmc(ranks: np.ndarray, top: int) -> np.ndarray:
    if ranks.size == 0:
        raise InvalidInputError("no subject has two or more sequences: leave-one-out identifies nobody")
    return np.array([np.mean(ranks <= r) for r in range(1, top + 1)])


def genuine_impostor(distances: np.ndarray, labels: Sequence[object]) -> tuple[np.ndarray, np.ndarray]:
    """Distances of the genuine pairs and of the impostor pairs (each unordered pair once)."""
    distances = _check(distances, labels)
    labels = np.asarray(labels, dtype=object)
    upper = np.triu_indices(len(labels), k=1)
    same = labels[upper[0]] == labels[upper[1]]
    return distances[upper][same], distances[upper][~same]


@dataclass(frozen=True)
class Roc:
    """The ROC as a staircase over thresholds (−∞ then every distinct distance, increasing):
    FAR and FRR at each."""

    thresholds: np.ndarray
    far: np.ndarray
    frr: np.ndarray


def roc(genuine: np.ndarray, impostor: np.ndarray) -> Roc:
    """FAR(t) = share of impostor distances ≤ t, FRR(t) = share of genuine distances > t."""
    genuine, impostor = np.sort(np.asarray(genuine, float)), np.sort(np.asarray(impostor, float))
    if genuine.size == 0 or impostor.size == 0:
        raise InvalidInputError("verification needs genuine and impostor pairs both")
    thresholds = np.concatenate([[-np.inf], np.unique(np.concatenate([genuine, impostor]))])
    far = np.searchsorted(impostor, thresholds, side="right") / impostor.size
    frr = 1.0 - np.searchsorted(genuine, thresholds, side="right") / genuine.size
    return Roc(thresholds, far, frr)


def equal_error_rate(genuine: np.ndarray, impostor: np.ndarray) -> float:
    """The EER: where the straight line between the last ROC point with FAR < FRR and the
    next one crosses FAR = FRR."""
    curve = roc(genuine, impostor)
    gap = curve.frr - curve.far
    k = int(np.argmax(gap <= 0))
    share = gap[k - 1] / (gap[k - 1] - gap[k])
    return float(curve.far[k - 1] + share * (curve.far[k] - curve.far[k - 1]))


@dataclass(frozen=True)
class Scores:
    """What one feature set achieves: rank-1 rate, CMC (ranks 1 …), EER, the ROC, and how many
    probes and pairs they are over."""

    rank1: float
    cmc: np.ndarray
    eer: float
    roc: Roc
    probes: int
    genuine_pairs: int
    impostor_pairs: int

    def to_json(self) -> dict:
        """The figures as plain numbers (the ROC left out)."""
        return {"rank1": float(self.rank1), "cmc": [float(v) for v in self.cmc], "eer": float(self.eer),
                "probes": self.probes, "genuine_pairs": self.genuine_pairs, "impostor_pairs": self.impostor_pairs}


def evaluate(distances: np.ndarray, labels: Sequence[object], max_rank: int | None = None) -> Scores:
    """Leave-one-out identification and verification over ``distances`` between ``labels``."""
    ranks = probe_ranks(distances, labels)
    curve = _cmc(ranks, max_rank if max_rank is not None else len(set(labels)))
    genuine, impostor = genuine_impostor(distances, labels)
    return Scores(float(curve[0]), curve, equal_error_rate(genuine, impostor), roc(genuine, impostor),
                  int(ranks.size), int(genuine.size), int(impostor.size))
