"""The ``gaitrs`` command, run as a user runs it."""

import os
import subprocess
import sys

from gaitrs.posecsv import read_pose_csv


def run(*arguments, cwd):
    return subprocess.run([sys.executable, "-m", "gaitrs", *arguments], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


def test_demo_needs_no_input_tracks_its_walker_and_says_what_it_wrote(tmp_path):
    result = run("demo", "--quiet", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    out = tmp_path / "gaitrs-demo"
    assert "gaitrs-demo/walk.mp4" in result.stdout and "truth.csv" in result.stdout
    rows = read_pose_csv(out / "truth.csv")
    assert len(rows) > 40 and all(row.status == "visible" for row in rows)
    assert len(list((out / "masks").glob("*.png"))) == len(rows)
    assert (out / "walk.mp4").stat().st_size > 10_000
    for name in ("pose.csv", "summary.json", "overlay.mp4", "angles.png", "pose.mot"):
        assert f"gaitrs-demo/{name}" in result.stdout
    assert len(read_pose_csv(out / "pose.csv")) == len(rows)
    errors = {line.split()[0]: line.split()[1:] for line in result.stdout.splitlines() if line.startswith("  ")}
    assert float(errors["hip"][0].rstrip("°")) < 5 and float(errors["knee"][0].rstrip("°")) < 5
    assert float(errors["pelvis"][0]) < 3


def test_synth_takes_a_walker_and_a_scene(tmp_path):
    result = run("synth", "-o", "seq", "--stature", "120", "--direction", "-1", "--size", "352x240",
                 "--frames", "12", "--gait", "opensim_subject01", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    rows = read_pose_csv(tmp_path / "seq" / "truth.csv")
    assert len(rows) == 12 and rows[1].pose.x < rows[0].pose.x


def test_bad_input_gets_one_line_and_a_nonzero_exit(tmp_path):
    for arguments in [("synth", "-o", "a", "--size", "10x10"), ("synth", "-o", "b", "--stature", "nan"),
                      ("synth", "-o", "c", "--size", "big")]:
        result = run(*arguments, cwd=tmp_path)
        assert result.returncode == 2, arguments
        assert len(result.stderr.strip().splitlines()) == 1, result.stderr
        assert "Traceback" not in result.stderr
    assert not (tmp_path / "a" / "truth.csv").exists()


def test_a_reader_gone_from_the_report_is_no_error(tmp_path):
    """``gaitrs track … | head -1``: the files are written whatever became of the lines saying
    so, the exit status is the job's, and nothing but the job's warnings reaches stderr (no
    "Broken pipe" error, no "Exception ignored" at exit), buffered or not."""
    assert run("synth", "-o", "seq", "--stature", "110", "--size", "320x240", "--frames", "30",
               cwd=tmp_path).returncode == 0
    for buffering in ("1", ""):
        read, write = os.pipe()
        os.close(read)  # the reader has gone before the first line
        out = tmp_path / f"out{buffering or 0}"
        env = {key: value for key, value in os.environ.items() if key != "PYTHONUNBUFFERED"}
        if buffering:
            env["PYTHONUNBUFFERED"] = buffering
        result = subprocess.run([sys.executable, "-m", "gaitrs", "track", "seq/walk.mp4", "-o", out, "--quiet"],
                                cwd=tmp_path, stdout=write, stderr=subprocess.PIPE, text=True, timeout=300, env=env)
        os.close(write)
        assert result.returncode == 0 and result.stderr == "", (buffering, result.stderr)
        assert len(read_pose_csv(out / "pose.csv")) == 30
