"""The silhouette baseline on real multi-subject data: the mean silhouette of each sample (a
gait energy image) compared by Euclidean distance, through the same evaluation as the gait
features (:mod:`.evaluation`).

The data are the USF HumanID gait challenge gallery as prepared by H. Lu (MPCA, IEEE TNN 2008):
``fea3D``, 32 × 22 × 10 × 731 silhouette samples of ten frames each (as shipped, 0 on the walker
and 1 on the background; the polarity does not change Euclidean distances), and ``gnd``, the 731
samples' subjects, 71 of them. ``shared/data/README.md`` gives the source and terms.
"""

from __future__ import annotations

import os

import numpy as np

from gaitrs.errors import InvalidInputError
from gaitrs.recognition.cohort import NORMALIZATIONS, cohort_normalize
from gaitrs.recognition.distances import pairwise
from gaitrs.recognition.evaluation import Scores, evaluate
from gaitrs.recognition.matfile import read_mat

__all__ = ["USF_GALLERY", "load_usf_gallery", "mean_silhouettes", "silhouette_baseline"]

USF_GALLERY = "silhouettes/usf_gait_gallery_32x22x10.mat"
"""The gallery's path inside the shared data folder."""


def load_usf_gallery(path: str | os.PathLike[str]) -> tuple[np.ndarray, np.ndarray]:
    """The samples (samples × frames × rows × columns, float 0/1) and their subjects (int)."""
    arrays = read_mat(path)
    if "fea3D" not in arrays or "gnd" not in arrays:
        raise InvalidInputError(f"{path}: expected the variables fea3D and gnd")
    samples = np.transpose(arrays["fea3D"], (3, 2, 0, 1))
    labels = arrays["gnd"].ravel().astype(int)
    if samples.shape[0] != labels.size:
        raise InvalidInputError(f"{path}: {samples.shape[0]} samples but {labels.size} labels")
    return samples, labels


def mean_silhouettes(samples: np.ndarray) -> np.ndarray:
    """Each sample's silhouette averaged over its frames, flattened: samples × (rows·columns)."""
    samples = np.asarray(samples, float)
    if samples.ndim != 4:
        raise InvalidInputError(f"samples must be samples × frames × rows × columns; got shape {samples.shape}")
    return samples.mean(axis=1).reshape(samples.shape[0], -1)


def silhouette_baseline(path: str | os.PathLike[str], max_rank: int = 20, normalize: str = "none") -> Scores:
    """Leave-one-out identification and verification of the gallery by mean silhouettes, the
    Euclidean distances as they are (``"none"``) or cohort-normalized (``"cohort"``, :mod:`.cohort`)."""
    if normalize not in NORMALIZATIONS:
        raise InvalidInputError(f"unknown normalization {normalize!r}; choose one of {', '.join(NORMALIZATIONS)}")
    samples, labels = load_usf_gallery(path)
    distances = pairwise(mean_silhouettes(samples))
    return evaluate(cohort_normalize(distances) if normalize == "cohort" else distances, labels.tolist(), max_rank)
