"""The evaluation on real labels: the silhouette baseline on the USF gait gallery (71 subjects),
and the MAT-file reader it needs."""

import os
from pathlib import Path

import numpy as np
import pytest

from gaitrs import InvalidInputError
from gaitrs.recognition.baseline import USF_GALLERY, load_usf_gallery, mean_silhouettes, silhouette_baseline
from gaitrs.recognition.matfile import read_mat

SHARED = Path(os.environ.get("GAITRS_SHARED_DATA", Path(__file__).resolve().parents[1] / ".." / "shared" / "data"))
GALLERY = SHARED / USF_GALLERY
needs_gallery = pytest.mark.skipif(not GALLERY.is_file(), reason=f"the USF gallery is not at {GALLERY}")


@needs_gallery
def test_the_gallery_reads_as_the_data_readme_says():
    samples, labels = load_usf_gallery(GALLERY)
    assert samples.shape == (731, 10, 32, 22)
    assert set(np.unique(samples)) == {0.0, 1.0}
    counts = np.bincount(labels)[1:]
    assert len(np.unique(labels)) == 71 and counts.min() == 7 and counts.max() == 14


@needs_gallery
def test_the_mean_silhouette_baseline_has_its_measured_figures():
    scores = silhouette_baseline(GALLERY)
    assert scores.probes == 731 and scores.genuine_pairs == 3499 and scores.impostor_pairs == 263316
    assert scores.rank1 == pytest.approx(0.6416, abs=5e-4)
    assert scores.cmc[4] == pytest.approx(0.8536, abs=5e-4) and scores.cmc[9] == pytest.approx(0.9234, abs=5e-4)
    assert scores.eer == pytest.approx(0.3298, abs=5e-4)
    assert np.all(np.diff(scores.cmc) >= 0)


@needs_gallery
def test_cohort_normalization_helps_on_real_labels_too():
    scores = silhouette_baseline(GALLERY, normalize="cohort")
    assert scores.rank1 == pytest.approx(0.6908, abs=5e-4) and scores.cmc[4] == pytest.approx(0.8646, abs=5e-4)
    assert scores.eer == pytest.approx(0.2935, abs=5e-4)
    with pytest.raises(InvalidInputError, match="normalization"):
        silhouette_baseline(GALLERY, normalize="t-norm")


def test_mean_silhouettes_average_over_the_frames():
    samples = np.zeros((2, 4, 3, 2))
    samples[1, :2] = 1.0
    assert mean_silhouettes(samples).tolist() == [[0.0] * 6, [0.5] * 6]
    with pytest.raises(InvalidInputError):
        mean_silhouettes(np.zeros((2, 3, 4)))


def test_files_that_are_not_level_5_mat_files_are_refused(tmp_path):
    (tmp_path / "a.mat").write_bytes(b"not a mat file at all" * 10)
    with pytest.raises(InvalidInputError, match="not a MATLAB level-5"):
        read_mat(tmp_path / "a.mat")
    header = b"MATLAB 5.0 MAT-file, Platform: x".ljust(124, b" ") + b"\x00\x02IM"
    (tmp_path / "b.mat").write_bytes(header)
    with pytest.raises(InvalidInputError, match="HDF5"):
        read_mat(tmp_path / "b.mat")
