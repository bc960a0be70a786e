"""The synthetic gallery: subjects of their own, tracked and recognized end to end (a small
version of benchmarks/recognition.py: 5 subjects × 3 sequences of 80 frames, 1–2 cycles each)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from gaitrs import gait_cycles
from gaitrs.recognition import gallery
from gaitrs.cli import main

SUBJECTS, SEQUENCES, FRAMES = 5, 3, 80
PX_PER_M, SIZE = 64.0, (420, 190)  # walkers about 110 px tall: smaller and faster than the benchmark's
VIDEO_PX_PER_M, VIDEO_SIZE = 90.0, (540, 250)  # about 160 px: through gaitrs track


def test_subjects_are_reproducible_and_within_normal_ranges():
    subjects = gallery.make_subjects(8, seed=4)
    again = gallery.make_subjects(8, seed=4)
    phase = np.linspace(0, 1, 50)
    for subject, same in zip(subjects, again):
        assert subject.cycle.angles(phase) == pytest.approx(same.cycle.angles(phase))
        assert 1.52 <= subject.stature_m <= 1.95 and 0.8 <= subject.width <= 1.25
        assert 90 <= subject.cadence <= 125 and 0.62 <= subject.stride_ratio <= 0.86
    for k, subject in enumerate(subjects):
        base = gait_cycles.load(gait_cycles.available()[k]).angles(phase)
        change = np.abs(subject.cycle.angles(phase) - base).max(axis=0)
        assert 0.1 < change.min() and change.max() < 20, subject.name
        # the left side varies as the right side half a cycle later
        own = subject.cycle.angles(phase) - base
        later = subject.cycle.angles(phase + 0.5) - gait_cycles.load(gait_cycles.available()[k]).angles(phase + 0.5)
        # (up to the range-of-motion scaling of the source's own left/right asymmetry)
        assert own[:, 0] == pytest.approx(later[:, 3], abs=0.5)


@pytest.fixture(scope="module")
def tracked(tmp_path_factory):
    from gaitrs.recognition.synthetic_tracks import track_synthetic

    root = tmp_path_factory.mktemp("gallery")
    lines = ["sequence,subject"]
    for subject in gallery.make_subjects(SUBJECTS, seed=11):
        pairs = gallery.sequences_of(subject, SEQUENCES, seed=500 + int(subject.name[1:]), px_per_m=PX_PER_M, size=SIZE)
        for i, (walker, scene) in enumerate(pairs):
            track_synthetic(root / "tracks" / f"{subject.name}_{i}", walker, scene, frames=FRAMES)
            lines.append(f"{subject.name}_{i},{subject.name}")
    (root / "labels.csv").write_text("\n".join(lines) + "\n")
    return root


def test_tracked_sequences_are_recognized(tracked):
    assert main(["recognize", str(tracked / "tracks"), "--labels", str(tracked / "labels.csv"),
                 "-o", str(tracked / "out")]) == 0
    report = json.loads((tracked / "out" / "report.json").read_text())
    assert report["excluded"] == [] and report["static_known"]
    assert all(entry["cycles"] >= 1 for entry in report["sequences"])
    # chance is a rank-1 rate of 1/5 and an EER of 1/2; measured (the defaults): dynamic 93 % and
    # 13 %, static 100 % and 0 %, fused 100 % and 6.7 %; with --distance shift, dynamic 100 % and
    # 6.7 % (with coverage_weight=0, cut_rhythm on or off, dynamic 87 % and 13 %, fused 100 % and
    # 3.3 %, the figures main's tracker gave; with the tracker of commit f5e9ed3 dynamic 87 % and
    # 18 %, fused 100 % and 6.7 %).
    # The bounds leave one or two of the 15 probes' worth of margin.
    assert report["normalize"] == "cohort"
    assert report["dynamic"]["rank1"] >= 0.66 and report["dynamic"]["eer"] <= 0.27
    assert report["fused"]["rank1"] >= 0.93 and report["fused"]["eer"] <= 0.12
    assert report["static"]["rank1"] >= 0.8 and report["static"]["eer"] <= 0.06
    assert main(["recognize", str(tracked / "tracks"), "--labels", str(tracked / "labels.csv"),
                 "-o", str(tracked / "shift"), "--distance", "shift"]) == 0
    shifted = json.loads((tracked / "shift" / "report.json").read_text())
    assert shifted["dynamic"]["rank1"] >= 0.86 and shifted["dynamic"]["eer"] <= 0.15


def test_the_fitted_model_and_gait_parameters_match_the_truth(tracked):
    report = json.loads((tracked / "out" / "report.json").read_text())
    for entry in report["sequences"]:
        truth = json.loads((tracked / "tracks" / entry["sequence"] / "truth.json").read_text())
        assert entry["stature"] == pytest.approx(truth["stature"], rel=0.04)
        assert entry["width"] == pytest.approx(truth["width"], abs=0.1)
        for found in entry["passes"]:
            assert found["cadence"] == pytest.approx(truth["cadence"], rel=0.05)
            assert found["stride_px"] == pytest.approx(truth["stride_px"], rel=0.06)


@pytest.fixture(scope="module")
def through_gaitrs_track(tmp_path_factory):
    """Two subjects × two sequences written as videos and tracked by ``gaitrs track``; the
    walkers about 160 px tall (at 110 px the tracker, through segmentation, confuses the legs of
    these short passes too often for a check per sequence)."""
    from gaitrs import synth

    root = tmp_path_factory.mktemp("videos")
    lines, truths = ["sequence,subject"], {}
    for subject in gallery.make_subjects(2, seed=11):
        pairs = gallery.sequences_of(subject, 2, seed=700 + int(subject.name[1:]), px_per_m=VIDEO_PX_PER_M,
                                     size=VIDEO_SIZE)
        for i, (walker, scene) in enumerate(pairs):
            name = f"{subject.name}_{i}"
            files = synth.write_sequence(root / "videos" / name, walker, scene, FRAMES)
            assert main(["track", str(files.video), "-o", str(root / "tracks" / name), "--quiet"]) == 0
            lines.append(f"{name},{subject.name}")
            truths[name] = walker
    (root / "labels.csv").write_text("\n".join(lines) + "\n")
    return root, truths


def test_the_folders_of_gaitrs_track_are_recognized_by_gaitrs_recognize(through_gaitrs_track):
    root, truths = through_gaitrs_track
    result = subprocess.run([sys.executable, "-m", "gaitrs", "recognize", "tracks", "--labels", "labels.csv",
                             "-o", "out", "--scale", str(1 / VIDEO_PX_PER_M)], cwd=root, capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr
    report = json.loads((root / "out" / "report.json").read_text())
    assert report["static_known"] and report["excluded"] == []
    assert [entry["sequence"] for entry in report["sequences"]] == sorted(truths)
    for entry in report["sequences"]:
        walker = truths[entry["sequence"]]
        assert entry["stature"] == pytest.approx(walker.stature, rel=0.04)  # measured within 1.3 %
        (found,) = entry["passes"]  # one crossing, one pass
        # one or two cycles in 80 frames: an event one frame off moves a 28-frame cycle by 3.6 %
        # (measured: cadence within 4.0 %, stride within 2.3 %, both worst on the one-cycle pass)
        assert found["cycles"] >= 1
        assert found["cadence"] == pytest.approx(120 * walker.cycles_per_second(), rel=0.07)
        stride = walker.speed() / walker.cycles_per_second()
        assert found["stride_px"] == pytest.approx(stride, rel=0.07)
        assert found["stride_m"] == pytest.approx(found["stride_px"] / VIDEO_PX_PER_M, rel=1e-9)
    for name in ("dynamic", "static", "fused"):
        assert report[name]["probes"] == 4 and report[name]["genuine_pairs"] == 2, name
    # the two subjects' builds are fitted 1.27–1.28 and 1.11–1.15 (measured): told apart; their
    # gaits, from one or two cycles each, are not (dynamic rank-1 1/2, EER 1/2); fused, the build
    # decides (rank-1 1, EER 0)
    assert report["static"]["rank1"] == 1.0 and report["static"]["eer"] == 0.0
    assert report["fused"]["rank1"] == 1.0 and report["fused"]["eer"] == 0.0
