"""``gaitrs recognize``, run as a user runs it, on track folders made from known gaits."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from gaitrs import Pose
from gaitrs.posecsv import PoseRow, write_pose_csv
from gaitrs.recognition import gallery

SUBJECTS = gallery.make_subjects(4, seed=3)


def write_track(folder, subject, seed, summary=True, frames=120):
    """A track folder as gaitrs track writes it: the subject's true angles with 1° noise."""
    rng = np.random.default_rng(seed)
    times = np.arange(frames) / 25.0
    angles = subject.cycle.angles(rng.uniform() + times * subject.cadence / 120) + rng.normal(0, 1.0, (frames, 10))
    rows = [PoseRow(i, t, Pose(50.0 + 100 * t, 150.0, *map(float, a)), 0.1, "tracked")
            for i, (t, a) in enumerate(zip(times, angles))]
    folder.mkdir(parents=True)
    write_pose_csv(folder / "pose.csv", rows)
    if summary:
        stature = subject.stature_m * 100 + rng.normal(0, 1.0)
        key = "model" if seed % 5 == 0 else "body_model"  # gaitrs track's key, and the other one read
        (folder / "summary.json").write_text(json.dumps({key: {"stature": stature, "width": subject.width}}))


def write_labels(path, names):
    """Labels for sequences called SUBJECT_N."""
    with open(path, "w", newline="") as file:
        csv.writer(file).writerows([("sequence", "subject"), *((name, name.split("_")[0]) for name in names)])


@pytest.fixture(scope="module")
def gallery_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("recognize")
    names = []
    for subject in SUBJECTS:
        for i in range(3):
            names.append(f"{subject.name}_{i}")
            write_track(root / "tracks" / names[-1], subject, seed=len(names))
    write_labels(root / "labels.csv", names)
    return root


def run(*arguments, cwd):
    return subprocess.run([sys.executable, "-m", "gaitrs", "recognize", *map(str, arguments)],
                          cwd=cwd, capture_output=True, text=True, timeout=120)


def test_recognize_writes_the_report_and_the_plots(gallery_dir):
    result = run(gallery_dir / "tracks", "--labels", gallery_dir / "labels.csv", "-o", "out", "--scale", "0.01",
                 cwd=gallery_dir)
    assert result.returncode == 0, result.stderr
    report = json.loads((gallery_dir / "out" / "report.json").read_text())
    for name in ("dynamic", "static", "fused"):
        assert report[name]["rank1"] == 1.0 and report[name]["eer"] == 0.0, name
        assert len(report[name]["cmc"]) == 4 and report[name]["cmc"][-1] == 1.0
        assert report[name]["probes"] == 12 and report[name]["genuine_pairs"] == 12
    assert report["distance"] == "euclidean" and report["normalize"] == "cohort"
    assert report["static_known"] and report["excluded"] == []
    first = report["sequences"][0]
    assert first["sequence"] == "s00_0" and first["subject"] == "s00" and first["cycles"] >= 3
    passed = first["passes"][0]
    assert passed["cadence"] == pytest.approx(SUBJECTS[0].cadence, abs=1.0)
    assert passed["stride_m"] == pytest.approx(passed["stride_px"] * 0.01)
    assert passed["stride_px"] == pytest.approx(100 * passed["cycle_s"], rel=0.01)
    assert report["plots"] == ["cmc.png", "roc.png"]
    for name in report["plots"]:
        assert (gallery_dir / "out" / name).read_bytes()[:4] == b"\x89PNG"
    assert "fused" in result.stdout and "rank-1 100.0%" in result.stdout and result.stderr == ""


def test_without_summaries_only_dynamic_features_are_evaluated(tmp_path):
    names = []
    for subject in SUBJECTS[:2]:
        for i in range(2):
            names.append(f"{subject.name}_{i}")
            write_track(tmp_path / names[-1], subject, seed=len(names), summary=False)
    write_track(tmp_path / f"{SUBJECTS[0].name}_short", SUBJECTS[0], seed=9, summary=False, frames=20)
    write_labels(tmp_path / "labels.csv", [*names, f"{SUBJECTS[0].name}_short"])
    result = run(tmp_path, "--labels", tmp_path / "labels.csv",
                 "-o", tmp_path / "out", "--distance", "shift", cwd=tmp_path)
    assert result.returncode == 3, result.stderr  # warnings: a sequence left out, no static features
    assert result.stderr.count("gaitrs recognize: warning: ") == 2 and "s00_short" in result.stderr
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert "static" not in report and "fused" not in report and not report["static_known"]
    assert report["dynamic"]["rank1"] == 1.0 and report["distance"] == "shift"
    assert report["excluded"] == [{"sequence": "s00_short", "reason": "no whole gait cycle"}]


def test_the_passes_of_the_summary_split_a_walk_there_and_back(tmp_path):
    subject = SUBJECTS[1]
    times = np.arange(200) / 25.0
    angles = subject.cycle.angles(times * subject.cadence / 120)
    x = np.where(times < 4, 50 + 100 * times, 450 - 100 * (times - 4))
    rows = [PoseRow(i, t, None if i in (30, 31) else Pose(float(xi), 150.0, *map(float, a)), 0.1, "tracked")
            for i, (t, xi, a) in enumerate(zip(times, x, angles))]
    for name, passes in (("s01_a", [{"frames": [0, 99]}, {"frames": [100, 199]}]), ("s01_b", None)):
        (tmp_path / name).mkdir()
        write_pose_csv(tmp_path / name / "pose.csv", rows)
        summary = {"body_model": {"stature": 170.0, "width": 1.0}} | ({"passes": passes} if passes else {})
        (tmp_path / name / "summary.json").write_text(json.dumps(summary))
    for i in range(2):  # a second subject, for impostor pairs
        write_track(tmp_path / f"s02_{i}", SUBJECTS[2], seed=20 + i)
    write_labels(tmp_path / "labels.csv", ["s01_a", "s01_b", "s02_0", "s02_1"])
    result = run(tmp_path, "--labels", tmp_path / "labels.csv", "-o", tmp_path / "out", cwd=tmp_path)
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    there_and_back = report["sequences"][0]["passes"]
    assert result.returncode == 0 and len(there_and_back) == 2, result.stderr
    for found in there_and_back:  # the two-frame gap bridged, the turn between the passes
        assert found["cadence"] == pytest.approx(subject.cadence, abs=1.0)
        assert found["stride_px"] == pytest.approx(100 * found["cycle_s"], rel=0.01)


@pytest.mark.parametrize("case", ["no labels file", "unlabelled", "bad header", "not a folder", "empty folder",
                                  "bad summary", "bad pose.csv", "bad scale", "bad shift"])
def test_bad_input_gets_one_line_and_status_2(gallery_dir, tmp_path, case):
    tracks, labels = gallery_dir / "tracks", gallery_dir / "labels.csv"
    if case == "no labels file":
        labels = tmp_path / "missing.csv"
    elif case == "unlabelled":
        write_labels(tmp_path / "labels.csv", ["s00_0"])
        labels = tmp_path / "labels.csv"
    elif case == "bad header":
        (tmp_path / "labels.csv").write_text("name,who\ns00_0,s00\n")
        labels = tmp_path / "labels.csv"
    elif case == "not a folder":
        tracks = tmp_path / "nowhere"
    elif case == "empty folder":
        tracks = tmp_path
    elif case == "bad summary":
        write_track(tmp_path / "s00_0", SUBJECTS[0], seed=1)
        (tmp_path / "s00_0" / "summary.json").write_text("{not json")
        tracks = tmp_path / "s00_0"
    elif case == "bad pose.csv":
        (tmp_path / "s00_0").mkdir()
        (tmp_path / "s00_0" / "pose.csv").write_text("frame,time_s\n0,0\n")
        tracks = tmp_path / "s00_0"
    options = {"bad scale": ("--scale", "-0.01"), "bad shift": ("--distance", "shift", "--max-shift", "-1")}
    result = run(tracks, "--labels", labels, "-o", tmp_path / "out", *options.get(case, ()), cwd=tmp_path)
    assert result.returncode == 2, (case, result.stdout)
    assert len(result.stderr.strip().splitlines()) == 1 and "Traceback" not in result.stderr, result.stderr
    assert result.stderr.startswith("gaitrs recognize: error: ")
    assert not (tmp_path / "out").exists()  # nothing written, not even the folder


def write_constant_track(folder, cycle, stature):
    """A track folder whose pose.csv depends only on ``cycle`` (same phase, no noise), so equal
    cycles give equal features, and whose body model is (``stature``, 1)."""
    times = np.arange(100) / 25.0
    angles = cycle.angles(times * 100.0 / 120)
    rows = [PoseRow(i, t, Pose(50.0 + 100 * t, 150.0, *map(float, a)), 0.1, "tracked")
            for i, (t, a) in enumerate(zip(times, angles))]
    folder.mkdir(parents=True)
    write_pose_csv(folder / "pose.csv", rows)
    (folder / "summary.json").write_text(json.dumps({"body_model": {"stature": stature, "width": 1.0}}))


def test_the_report_has_the_known_answer_where_each_feature_confuses_two_subjects(tmp_path):
    # The paper's plain distances and sum rule (--normalize none --fusion sum). a and b walk
    # alike but differ in stature; c and d differ in gait but not in stature. Each feature alone
    # ties two subjects, and a tie counts against the probe: rank-1 4/8, the CMC (0.5, 1, 1, 1);
    # the genuine pairs and 4 of the 24 impostor pairs lie at distance 0, so the ROC runs from
    # (FAR 0, FRR 1) to (1/6, 0) and the EER is 1/7. Fused, every probe is right.
    same, one, other = (subject.cycle for subject in SUBJECTS[:3])
    bodies = {"a": (same, 160.0), "b": (same, 180.0), "c": (one, 170.0), "d": (other, 170.0)}
    names = [f"{subject}_{i}" for subject in bodies for i in range(2)]
    for name in names:
        write_constant_track(tmp_path / "tracks" / name, *bodies[name[0]])
    write_labels(tmp_path / "labels.csv", names)
    result = run(tmp_path / "tracks", "--labels", tmp_path / "labels.csv", "-o", "out", "--normalize", "none",
                 "--fusion", "sum", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert (report["normalize"], report["fusion"]) == ("none", "sum")
    for name in ("dynamic", "static"):
        assert report[name]["rank1"] == 0.5 and report[name]["cmc"] == [0.5, 1.0, 1.0, 1.0], name
        assert report[name]["eer"] == pytest.approx(1 / 7, abs=1e-12), name
        assert (report[name]["genuine_pairs"], report[name]["impostor_pairs"]) == (4, 24)
    assert report["fused"]["rank1"] == 1.0 and report["fused"]["cmc"][0] == 1.0 and report["fused"]["eer"] == 0.0
    assert [entry["stature"] for entry in report["sequences"]] == [160.0, 160.0, 180.0, 180.0, 170.0, 170.0,
                                                                   170.0, 170.0]
    assert "dynamic  rank-1  50.0%  EER  14.3%  (8 probes)" in result.stdout


def test_the_report_agrees_with_the_python_api(gallery_dir):
    import gaitrs
    from gaitrs.posecsv import read_pose_csv

    result = run(gallery_dir / "tracks", "--labels", gallery_dir / "labels.csv", "-o", "api", "--distance",
                 "shift", "--max-shift", "2", cwd=gallery_dir)
    assert result.returncode == 0, result.stderr
    report = json.loads((gallery_dir / "api" / "report.json").read_text())
    folders = sorted((gallery_dir / "tracks").iterdir())
    gaits = []
    for folder in folders:
        model = json.loads((folder / "summary.json").read_text())
        model = model.get("body_model") or model["model"]
        gaits.append(gaitrs.sequence_gait(folder.name, read_pose_csv(folder / "pose.csv"),
                                          (model["stature"], model["width"])))
    labels = [folder.name.split("_")[0] for folder in folders]
    scores = gaitrs.recognize(gaits, labels, distance="shift", max_shift=2)
    arrays = gaitrs.recognize_arrays(np.array([g.dynamic_feature() for g in gaits]), labels,
                                     np.array([g.static_feature() for g in gaits]), distance="shift", max_shift=2)
    for name in ("dynamic", "static", "fused"):
        assert report[name] == scores[name].to_json() == arrays[name].to_json(), name
    assert [entry["cycles"] for entry in report["sequences"]] == [g.cycles.shape[0] for g in gaits]


def test_gaitrs_lists_the_command(tmp_path):
    result = subprocess.run([sys.executable, "-m", "gaitrs", "--help"], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and "recognize" in result.stdout
    result = run("--help", cwd=tmp_path)
    assert result.returncode == 0 and "--labels" in result.stdout and "--scale" in result.stdout
