"""Recognition of sequences from their gait: the Python API behind ``gaitrs recognize``.

:func:`sequence_gait` turns one tracked sequence (rows of ``pose.csv`` and its fitted body
model) into a :class:`SequenceGait`: its phase-aligned cycles, their mean (the dynamic feature),
the gait parameters of each pass and the static features (stature, build).
:func:`recognize_arrays` evaluates dynamic, static and fused features on arrays, each distance
matrix cohort-normalized by default (:mod:`.cohort`) and the dynamic distances weighted in the
fusion by how reliable each pair's tracking looks (:mod:`.fusion`); :func:`recognize` does the
same on :class:`SequenceGait` objects.

>>> import numpy as np
>>> phase = np.arange(64) / 64
>>> cycles = [np.stack([30 * np.sin(2 * np.pi * (phase + s / 8))] * 4, axis=1) for s in range(3)]
>>> dynamic = np.array([c + noise for c in cycles for noise in (0.0, 0.5)])
>>> scores = recognize_arrays(dynamic, ["a", "a", "b", "b", "c", "c"])
>>> scores["dynamic"].rank1, scores["dynamic"].eer
(1.0, 0.0)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial

import numpy as np

from gaitrs.errors import InvalidInputError
from gaitrs.posecsv import PoseRow
from gaitrs.recognition.cohort import NORMALIZATIONS, cohort_normalize
from gaitrs.recognition.cycles import CYCLE_SAMPLES, GaitParameters
from gaitrs.recognition.distances import DEFAULT_MAX_SHIFT, euclidean, pairwise, shift_tolerant, static_distances
from gaitrs.recognition.evaluation import Scores, evaluate
from gaitrs.recognition.fusion import FUSIONS, fuse, pair_reliability
from gaitrs.recognition.passes import DYNAMIC_JOINTS, pass_cycles, split_passes

__all__ = ["DISTANCES", "FUSIONS", "NORMALIZATIONS", "SequenceGait", "recognize", "recognize_arrays", "sequence_gait"]

DISTANCES = ("euclidean", "shift")
"""Dynamic distances: the paper's Euclidean, or the smallest over small circular shifts."""


@dataclass(frozen=True)
class SequenceGait:
    """One sequence's gait.

    Attributes:
        name: the sequence's name (its track folder's name).
        cycles: every kept cycle of every pass, cycles × samples × :data:`DYNAMIC_JOINTS`.
        passes: the gait parameters of each pass that holds a whole cycle.
        stature: the fitted body model's stature (px), ``None`` when unknown.
        width: the fitted body model's build factor, ``None`` when unknown.
    """

    name: str
    cycles: np.ndarray
    passes: tuple[GaitParameters, ...]
    stature: float | None = None
    width: float | None = None

    def dynamic_feature(self) -> np.ndarray:
        """The mean cycle, samples × joints (degrees); the sequence must hold a cycle."""
        if self.cycles.shape[0] == 0:
            raise InvalidInputError(f"{self.name}: no whole gait cycle found")
        return self.cycles.mean(axis=0)

    def static_feature(self) -> np.ndarray | None:
        """(stature, width), or ``None`` when the body model is unknown."""
        if self.stature is None or self.width is None:
            return None
        return np.array([self.stature, self.width], float)


def sequence_gait(
    name: str,
    rows: Sequence[PoseRow],
    model: tuple[float, float] | None = None,
    scale_m_per_px: float | None = None,
    samples: int = CYCLE_SAMPLES,
    passes: Sequence[tuple[int, int]] | None = None,
) -> SequenceGait:
    """The gait of one tracked sequence; ``model`` is its (stature, width) where known,
    ``passes`` the (first, last) frames of its walking passes where known."""
    if scale_m_per_px is not None and not (np.isfinite(scale_m_per_px) and scale_m_per_px > 0):
        raise InvalidInputError(f"the scale must be a positive number of metres per pixel, got {scale_m_per_px}")
    found = [pass_cycles(walk, scale_m_per_px, samples) for walk in split_passes(rows, passes)]
    cycles = [c for c, _ in found if c.shape[0] > 0]
    stacked = np.concatenate(cycles) if cycles else np.empty((0, samples, len(DYNAMIC_JOINTS)))
    stature, width = model if model is not None else (None, None)
    return SequenceGait(name, stacked, tuple(p for _, p in found if p is not None), stature, width)


def _dynamic_distances(dynamic: np.ndarray, distance: str, max_shift: int) -> np.ndarray:
    if distance not in DISTANCES:
        raise InvalidInputError(f"unknown distance {distance!r}; choose one of {', '.join(DISTANCES)}")
    if max_shift < 0:
        raise InvalidInputError(f"the largest shift must be 0 or more samples, got {max_shift}")
    metric = euclidean if distance == "euclidean" else partial(shift_tolerant, max_shift=max_shift)
    return pairwise(dynamic, metric)


def _check_choice(what: str, value: str, choices: Sequence[str]) -> None:
    if value not in choices:
        raise InvalidInputError(f"unknown {what} {value!r}; choose one of {', '.join(choices)}")


def recognize_arrays(
    dynamic: np.ndarray,
    labels: Sequence[object],
    static: np.ndarray | None = None,
    distance: str = "euclidean",
    max_shift: int = DEFAULT_MAX_SHIFT,
    weights: tuple[float, float] = (1.0, 1.0),
    max_rank: int | None = None,
    normalize: str = "cohort",
    fusion: str = "reliability",
) -> dict[str, Scores]:
    """Leave-one-out identification and verification of n labelled sequences.

    Args:
        dynamic: mean cycles, n × samples × joints (degrees).
        labels: the n sequences' subjects.
        static: n × features (stature, width), or ``None`` for dynamic features alone.
        distance: ``"euclidean"`` or ``"shift"`` (:data:`DISTANCES`) for the dynamic features.
        max_shift: the shifts ``"shift"`` tries each way, in samples.
        weights: of the dynamic and the static distances in the fusion.
        max_rank: the CMC's last rank (default: the number of subjects).
        normalize: ``"cohort"`` normalizes each distance matrix by each sequence's distances to
            the others (:mod:`.cohort`) before evaluation and fusion; ``"none"`` keeps the
            distances as they are (:data:`NORMALIZATIONS`).
        fusion: ``"reliability"`` weighs each pair's dynamic distance by its
            :func:`~gaitrs.recognition.fusion.pair_reliability` (from the plain dynamic distances);
            ``"sum"`` is the plain sum rule (:data:`~gaitrs.recognition.fusion.FUSIONS`).

    Returns:
        :class:`Scores` under ``"dynamic"``, and with ``static`` under ``"static"`` and ``"fused"``.
    """
    dynamic = np.asarray(dynamic, float)
    if dynamic.ndim != 3 or dynamic.shape[0] != len(labels):
        raise InvalidInputError(f"dynamic features must be n × samples × joints for {len(labels)} labels; "
                                f"got shape {dynamic.shape}")
    _check_choice("normalization", normalize, NORMALIZATIONS)
    _check_choice("fusion", fusion, FUSIONS)
    normalized = cohort_normalize if normalize == "cohort" else np.asarray
    plain = _dynamic_distances(dynamic, distance, max_shift)
    dynamic_matrix = normalized(plain)
    scores = {"dynamic": evaluate(dynamic_matrix, labels, max_rank)}
    if static is not None:
        static_matrix = static_distances(static)
        if static_matrix.shape[0] != len(labels):
            raise InvalidInputError(f"static features must have one row per label; got {static_matrix.shape[0]}")
        static_matrix = normalized(static_matrix)
        scores["static"] = evaluate(static_matrix, labels, max_rank)
        dynamic_weight = weights[0] * (pair_reliability(plain) if fusion == "reliability" else 1.0)
        fused = fuse([dynamic_matrix, static_matrix], [dynamic_weight, weights[1]])
        scores["fused"] = evaluate(fused, labels, max_rank)
    return scores


def recognize(gaits: Sequence[SequenceGait], labels: Sequence[object], **options) -> dict[str, Scores]:
    """:func:`recognize_arrays` on sequences' gaits: static and fused features where every
    sequence's body model is known. ``options`` are those of :func:`recognize_arrays`."""
    dynamic = np.array([gait.dynamic_feature() for gait in gaits])
    statics = [gait.static_feature() for gait in gaits]
    static = np.array(statics) if all(s is not None for s in statics) else None
    return recognize_arrays(dynamic, labels, static, **options)
