"""``gaitrs track``, run as a user runs it, on short synthetic videos (and the real indoor one
where ../shared/data is present): the files' contents, the walking passes, and bad input."""

import csv
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from gaitrs import synth
from gaitrs.mot import MOT_COLUMNS
from gaitrs.posecsv import POSE_COLUMNS, read_pose_csv

TRACKER_STATUSES = {"tracked", "initialized", "recovered"}
SCENE = synth.Scene(320, 240, fps=25.0, seed=4)
WALKER = synth.Walker(stature=150, gait="cgm23", direction=1)


def gaitrs(*arguments, cwd):
    return subprocess.run([sys.executable, "-m", "gaitrs", *map(str, arguments)], cwd=cwd, capture_output=True,
                          text=True, timeout=120)


def shared_data() -> Path:
    default = Path(__file__).resolve().parents[1].parent / "shared" / "data"
    return Path(os.environ.get("GAITRS_SHARED_DATA", default))


def one_line(result) -> str:
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    return lines[0]


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    """A synthetic walk (mp4) with its truth and silhouettes, tracked once into ``out``."""
    folder = tmp_path_factory.mktemp("walk")
    files = synth.write_sequence(folder, WALKER, SCENE, masks=True)
    result = gaitrs("track", files.video, "-o", "out", "--quiet", cwd=folder)
    assert result.returncode == 0, result.stderr
    return files, folder / "out", result


def test_pose_csv_has_one_row_per_frame_in_the_contracts_columns(walk):
    files, out, _ = walk
    text = (out / "pose.csv").read_text()
    assert text.splitlines()[0] == ",".join(POSE_COLUMNS) and "nan" not in text.lower()
    rows = read_pose_csv(out / "pose.csv")
    assert [row.frame for row in rows] == list(range(files.frames))
    assert all(row.time_s == pytest.approx(row.frame / SCENE.fps) for row in rows)
    assert all(row.pose is not None and row.status in TRACKER_STATUSES for row in rows)


def test_the_poses_match_the_synthetic_truth(walk):
    files, out, _ = walk
    found, truth = read_pose_csv(out / "pose.csv"), read_pose_csv(files.truth)
    error = {name: np.median([abs(getattr(f.pose, name) - getattr(t.pose, name)) for f, t in zip(found, truth)])
             for name in ("hip_r", "knee_r", "hip_l", "knee_l")}
    pelvis = np.median([np.hypot(f.pose.x - t.pose.x, f.pose.y - t.pose.y) for f, t in zip(found, truth)])
    assert error["hip_r"] < 5 and error["knee_r"] < 5, error  # the near side (facing right)
    assert error["hip_l"] < 8 and error["knee_l"] < 8, error
    assert pelvis < 3


def test_summary_json_describes_the_input_the_model_and_the_pass(walk):
    files, out, _ = walk
    summary = json.loads((out / "summary.json").read_text())
    assert summary["input"].endswith("walk.mp4") and summary["kind"] == "video"
    assert (summary["frames"], summary["fps"], summary["size"]) == (files.frames, 25.0, [320, 240])
    assert summary["body_model"]["stature"] == pytest.approx(WALKER.stature, rel=0.05)
    (walk_pass,) = summary["passes"]
    assert walk_pass["frames"] == [0, files.frames - 1] and (walk_pass["motion"], walk_pass["facing"]) == (1, 1)
    assert sum(walk_pass["statuses"].values()) == sum(summary["statuses"].values()) == files.frames
    assert -20 < walk_pass["angle_ranges"]["hip_r"][0] < 0 < 20 < walk_pass["angle_ranges"]["hip_r"][1] < 40
    for clock in ("seconds", "cpu_seconds"):
        assert set(summary[clock]) == {"decode", "background", "segmentation", "tracking", "writing", "total"}
        assert all(value >= 0 for value in summary[clock].values())
    assert summary["truncated"] is None and summary["warnings"] == []


def test_smooth_0_writes_the_poses_as_fitted_and_the_default_filters_them(walk):
    """``--smooth 0``: the poses as the tracker fitted them (``summary.json`` says no smoothing),
    closer to the truth filtered (the default 6 Hz), their knees' second difference lower, the
    overlay (which draws the fit) and the statuses the same."""
    files, out, _ = walk
    raw_out = out.parent / "raw"
    result = gaitrs("track", files.video, "-o", raw_out, "--quiet", "--smooth", "0", cwd=out.parent)
    assert result.returncode == 0, result.stderr
    summaries = [json.loads((folder / "summary.json").read_text()) for folder in (out, raw_out)]
    assert summaries[0]["smoothing"]["cutoff_hz"] == 6.0 and summaries[1]["smoothing"] is None
    filtered, raw, truth = (read_pose_csv(path) for path in (out / "pose.csv", raw_out / "pose.csv", files.truth))
    assert [row.status for row in filtered] == [row.status for row in raw]
    assert (out / "overlay.mp4").read_bytes() == (raw_out / "overlay.mp4").read_bytes()

    def knees(rows):
        return np.array([[row.pose.knee_l, row.pose.knee_r] for row in rows])

    jag = [np.abs(np.diff(knees(rows), 2, axis=0)).mean() for rows in (filtered, raw)]
    error = [np.abs(knees(rows) - knees(truth)).mean() for rows in (filtered, raw)]
    assert jag[0] < 0.8 * jag[1] and error[0] < error[1], (jag, error)


def test_no_overlay_and_no_plot_write_the_tables_alone(walk):
    """``--no-overlay --no-plot``: pose.csv, pose.mot and summary.json, the same as with every
    output, and summary.json's files saying so; cheaper by the overlay's and the plot's CPU."""
    files, out, _ = walk
    lean = out.parent / "lean"
    result = gaitrs("track", files.video, "-o", lean, "--quiet", "--no-overlay", "--no-plot", cwd=out.parent)
    assert result.returncode == 0, result.stderr
    assert sorted(path.name for path in lean.iterdir()) == ["pose.csv", "pose.mot", "summary.json"]
    assert "overlay" not in result.stdout and "angle curves" not in result.stdout
    summaries = [json.loads((folder / "summary.json").read_text()) for folder in (out, lean)]
    assert summaries[1]["files"] == {"pose": "pose.csv", "summary": "summary.json", "mot": "pose.mot"}
    for name in ("pose.csv", "pose.mot"):
        assert (lean / name).read_bytes() == (out / name).read_bytes()
    assert summaries[1]["passes"] == summaries[0]["passes"]
    assert summaries[1]["cpu_seconds"]["writing"] < summaries[0]["cpu_seconds"]["writing"]


def test_a_negative_smoothing_cut_off_is_one_clear_line(tmp_path, walk):
    files, _, _ = walk
    result = gaitrs("track", files.video, "-o", "out", "--smooth", "-1", cwd=tmp_path)
    assert result.returncode == 2 and "smoothing cut-off" in one_line(result) and not (tmp_path / "out").exists()


def test_the_mot_file_is_an_opensim_motion_with_flexion_negative_knees(walk):
    files, out, _ = walk
    lines = (out / "pose.mot").read_text().splitlines()
    assert lines[:6] == ["walk", "version=1", f"nRows={files.frames}", "nColumns=11", "inDegrees=yes", "endheader"]
    header = lines[6].split("\t")
    assert header == ["time", *(column for column, _, _ in MOT_COLUMNS)]
    assert header[1:4] == ["hip_flexion_r", "knee_angle_r", "ankle_angle_r"] and "elbow_flex_l" in header
    rows = [dict(zip(header, map(float, line.split("\t")), strict=True)) for line in lines[7:]]
    poses = read_pose_csv(out / "pose.csv")
    assert len(rows) == files.frames
    for row, pose in zip(rows, poses):
        assert row["time"] == pytest.approx(pose.time_s)
        assert row["knee_angle_r"] == pytest.approx(-pose.pose.knee_r, abs=1e-3)
        assert row["hip_flexion_l"] == pytest.approx(pose.pose.hip_l, abs=1e-3)


def test_the_overlay_has_every_frame_with_the_model_drawn(walk):
    files, out, _ = walk
    capture = cv2.VideoCapture(str(out / "overlay.mp4"))
    frames = []
    while (image := capture.read()[1]) is not None:
        frames.append(image)
    assert len(frames) == files.frames and frames[0].shape == (240, 320, 3)
    amber = cv2.inRange(frames[10], (0, 150, 200), (90, 255, 255))  # the near side's outline
    assert amber.sum() / 255 > 50


def test_angles_png_is_a_picture(walk):
    _, out, _ = walk
    assert (out / "angles.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert cv2.imread(str(out / "angles.png")).shape == (1100, 1000, 3)


def test_the_output_folder_holds_only_whole_files(walk):
    _, out, result = walk
    assert sorted(p.name for p in out.iterdir()) == ["angles.png", "overlay.mp4", "pose.csv", "pose.mot", "summary.json"]
    assert not list(out.parent.glob(".out.partial-*"))
    assert "out/pose.csv" in result.stdout and "moving right, facing right" in result.stdout


def test_a_range_keeps_the_inputs_frame_numbers(walk):
    files, out, _ = walk
    result = gaitrs("track", files.video, "-o", "part", "--start", 5, "--end", 25, "--quiet", cwd=out.parent)
    assert result.returncode == 0, result.stderr
    rows = read_pose_csv(out.parent / "part" / "pose.csv")
    assert [row.frame for row in rows] == list(range(5, 25))
    assert rows[0].time_s == pytest.approx(5 / SCENE.fps)
    summary = json.loads((out.parent / "part" / "summary.json").read_text())
    assert summary["frames"] == 20 and summary["frame_range"] == [5, 24]


def test_a_folder_of_silhouettes_is_tracked_without_a_background(walk):
    files, out, _ = walk
    result = gaitrs("track", files.masks, "-o", "silhouettes", "--quiet", cwd=out.parent)
    assert result.returncode == 0, result.stderr
    summary = json.loads((out.parent / "silhouettes" / "summary.json").read_text())
    assert summary["kind"] == "silhouettes" and summary["frames"] == files.frames
    found, truth = read_pose_csv(out.parent / "silhouettes" / "pose.csv"), read_pose_csv(files.truth)
    assert np.median([abs(f.pose.hip_r - t.pose.hip_r) for f, t in zip(found, truth)]) < 5


def test_walking_backward_is_a_second_pass_with_the_same_facing(tmp_path):
    """A walker crossing leftward, then the same frames reversed: walking backward, rightward,
    still facing left (the real indoor video's two passes)."""
    frames = [shot.image for shot in synth.render_sequence(synth.Walker(stature=150, direction=-1), SCENE)]
    writer = cv2.VideoWriter(str(tmp_path / "there_and_back.avi"), cv2.VideoWriter_fourcc(*"MJPG"), SCENE.fps,
                             (SCENE.width, SCENE.height))
    for image in frames + frames[::-1]:
        writer.write(image)
    writer.release()
    result = gaitrs("track", "there_and_back.avi", "-o", "out", "--quiet", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    passes = json.loads((tmp_path / "out" / "summary.json").read_text())["passes"]
    assert [(p["motion"], p["facing"]) for p in passes] == [(-1, -1), (1, -1)]
    assert abs(passes[0]["frames"][1] - (len(frames) - 1)) <= 3 and passes[1]["frames"][1] == 2 * len(frames) - 1
    assert "moving left, facing left" in result.stdout and "moving right, facing left" in result.stdout


# --- bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize("make, message", [
    (lambda folder: folder / "missing.mp4", "no such file"),
    (lambda folder: (folder / "notes.mp4").write_text("not a video") and folder / "notes.mp4", "not a video"),
    (lambda folder: (folder / "empty").mkdir() or folder / "empty", "holds no"),
])
def test_unusable_input_gets_one_line_exit_2_and_no_files(tmp_path, make, message):
    result = gaitrs("track", make(tmp_path), "-o", "out", cwd=tmp_path)
    assert result.returncode == 2 and message in one_line(result)
    assert not (tmp_path / "out").exists() and not list(tmp_path.glob(".out.partial-*"))


def test_a_start_past_the_end_and_bad_options_are_errors(walk, tmp_path):
    files, _, _ = walk
    for options, message in [(("--start", 500), "no frames from 500 on"), (("--stature", 0), "stature must be"),
                             (("--resize", -5), "resize must be")]:
        result = gaitrs("track", files.video, "-o", "out", "--quiet", *options, cwd=tmp_path)
        assert result.returncode == 2 and message in one_line(result), options
    (tmp_path / "taken").write_text("")
    result = gaitrs("track", files.video, "-o", "taken", "--quiet", cwd=tmp_path)
    assert result.returncode == 2 and "is not a folder" in one_line(result)


def test_a_person_too_small_to_fit_is_an_error(tmp_path):
    video = synth.write_sequence(tmp_path, synth.Walker(stature=30), synth.Scene(160, 120), frames=12).video
    result = gaitrs("track", video, "-o", "out", "--quiet", cwd=tmp_path)
    assert result.returncode == 2
    assert re.search(r"the person is only 3\d px tall; tracking needs at least 40 px$", one_line(result))
    assert not (tmp_path / "out").exists()


def test_a_truncated_video_is_tracked_as_far_as_it_decodes(walk, tmp_path):
    files, _, _ = walk
    capture = cv2.VideoCapture(str(files.video))
    writer = cv2.VideoWriter(str(tmp_path / "whole.avi"), cv2.VideoWriter_fourcc(*"MJPG"), SCENE.fps,
                             (SCENE.width, SCENE.height))
    while (image := capture.read()[1]) is not None:
        writer.write(image)
    writer.release()
    data = (tmp_path / "whole.avi").read_bytes()
    (tmp_path / "cut.avi").write_bytes(data[: len(data) // 2])
    result = gaitrs("track", "cut.avi", "-o", "out", "--quiet", cwd=tmp_path)
    assert result.returncode == 3
    line = one_line(result)
    assert line.startswith("gaitrs track: warning: cut.avi: decoding stopped at frame") and f"of {files.frames}" in line
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    stopped = summary["truncated"]["stopped_at"]
    assert 0 < stopped < files.frames and summary["truncated"]["expected"] == files.frames
    assert len(read_pose_csv(tmp_path / "out" / "pose.csv")) == stopped == summary["frames"]


def test_no_person_at_all_writes_empty_rows_and_warns(tmp_path):
    scene = synth.Scene(160, 120)
    wall = synth.background(scene).astype(float)
    rng = np.random.default_rng(1)
    writer = cv2.VideoWriter(str(tmp_path / "empty.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 25.0, (160, 120))
    for _ in range(15):
        writer.write(np.clip(wall + rng.normal(0, 3, wall.shape), 0, 255).astype(np.uint8))
    writer.release()
    result = gaitrs("track", "empty.avi", "-o", "out", "--quiet", cwd=tmp_path)
    assert result.returncode == 3 and "no person was seen in any of the 15 frames" in one_line(result)
    with open(tmp_path / "out" / "pose.csv", newline="") as table:
        rows = list(csv.DictReader(table))
    assert len(rows) == 15 and all(row["x"] == "" and row["status"] == "no person" for row in rows)
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["passes"] == [] and summary["body_model"] is None
    assert (tmp_path / "out" / "pose.mot").read_text().splitlines()[2] == "nRows=0"


def test_ctrl_c_leaves_nothing_behind(walk, tmp_path):
    files, _, _ = walk
    process = subprocess.Popen([sys.executable, "-m", "gaitrs", "track", str(files.video), "-o", "out", "--quiet"],
                               cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while not list(tmp_path.glob(".out.partial-*")) and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.005)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=30)
    assert process.returncode == 130 and stderr.strip().endswith("interrupted; no file was left half-written")
    assert not (tmp_path / "out").exists() and not list(tmp_path.glob(".out.partial-*"))


# --- the real indoor video -------------------------------------------------------------------


# Where her feet are furthest apart in each half gait cycle (the segmented silhouette's foot
# spread above the middle of its range between two of its minima, where the legs cross; found
# by looking at the video, docs/manual.md's real-video paragraph), one leg is ahead, the same one
# through a window and the other in the next. In the first window her left (near) leg is ahead:
# her left arm, with the watch, swings back at frame 58.
STRIDE_WINDOWS = {
    "forward": [(55, 62), (70, 78), (86, 94), (101, 109), (117, 125), (133, 142), (150, 157)],
    "backward": [(188, 200), (208, 220), (225, 234), (240, 250), (258, 265), (274, 280), (287, 296),
                 (302, 312), (320, 328)],
}


def wrong_leg_ahead(rows: dict[int, dict], windows: list[tuple[int, int]], first: int | None) -> int:
    """Frames of ``windows`` where ``hip_l − hip_r`` has the wrong sign: +``first`` in the
    first window, alternating after; ``first=None`` takes the sign most frames agree with."""
    signs = [(np.sign(float(rows[i]["hip_l"]) - float(rows[i]["hip_r"])), (-1) ** k)
             for k, (a, b) in enumerate(windows) for i in range(a, b + 1) if rows[i]["x"] != ""]
    agree = sum(sign == expected for sign, expected in signs)
    if first is None:
        return min(agree, len(signs) - agree)
    return len(signs) - agree if first > 0 else agree


def ankle_at_limit(rows: dict[int, dict], frames: tuple[int, int]) -> float:
    """The share of the frames ``frames[0] … frames[1]`` with a pose where either ankle is at
    the tracker's limit (its range of motion, −50…+35°)."""
    posed = [rows[i] for i in range(frames[0], frames[1] + 1) if rows[i]["x"] != ""]
    return float(np.mean([any(not -49.9 < float(row[f"ankle_{side}"]) < 34.9 for side in "lr") for row in posed]))


def knee_jag(rows: dict[int, dict], frames: tuple[int, int]) -> float:
    """The knees' mean |second difference| over the frames ``frames[0] … frames[1]``, degrees a
    frame, over each three consecutive frames with a pose: how jagged the curves are (a walker's
    knee at 25–30 frames/s: about 2°)."""
    knees = np.array([[float(rows[i][f"knee_{side}"]) if rows[i]["x"] != "" else np.nan for side in "lr"]
                      for i in range(frames[0], frames[1] + 1)])
    return float(np.nanmean(np.abs(np.diff(knees, 2, axis=0))))


def periodicity(rows: dict[int, dict], frames: tuple[int, int], column: str) -> tuple[int, float]:
    """The lag, 20–45 frames (0.7–1.5 s at 30 frames/s), at which ``column``'s curve over frames
    ``frames[0] … frames[1]`` (all with a pose) best matches itself, and its autocorrelation there
    (1 for a curve that repeats exactly; over ``n`` frames at most ``(n − lag) / n``)."""
    curve = np.array([float(rows[i][column]) for i in range(frames[0], frames[1] + 1)])
    curve -= curve.mean()
    correlation = np.correlate(curve, curve, "full")[len(curve) - 1 :] / (curve @ curve)
    lag = 20 + int(np.argmax(correlation[20:46]))
    return lag, float(correlation[lag])


def test_the_real_indoor_video_gives_two_passes_facing_left(tmp_path):
    """She walks right→left, stops, walks backward left→right, facing left all the while.
    Measured at the default 640 px (docs/manual.md), the angles low-pass filtered at 6 Hz as written
    (`gaitrs.smoothing`): the knees' mean second difference 5.2° and 4.4° a frame in the two
    passes (as fitted, `--smooth 0`, 12.2° and 11.7°); the legs the wrong way round in 3 of the
    forward pass's 62 window frames and 13 of the backward pass's 92, with the camera level at
    her hips (`gaitrs.horizon`) and the joints' spacing in depth from her stature: then the
    knees' second difference 4.0° and 3.6°, an ankle at its limit in 12.7 % and 5.8 % of the
    passes' frames (the far ankle, hidden behind the near leg, at +35° in 10 frames of the
    forward pass), hips and knees repeating at her stride with autocorrelation 0.54–0.67 and
    0.41–0.67 (before those two, the horizon at the image's centre and the spacing times her
    build of 1.6: 3 and 11 frames the wrong way round, as fitted 3 and 10, an ankle at its limit
    in 6 % and 8 %; before each tracked joint was kept within its window of the last frame and
    the ankles polished only, 5 and 13; before the
    silhouette's halo and floor shadow were removed and whole poses compared by how much
    silhouette they explain, 12 and 22; main's tracker of commit eb30ba8, 5 and 14); facing left
    in 100 % of both passes' frames (99 % and 100 % at eb30ba8; 71 % and 100 % before that: her
    entry, cut by the image's side, was fitted facing right); before the level camera an ankle at
    its limit in 6 % and 8 % of the passes' frames (as fitted 9 % and 14 %; 20 % and 19 % before the window and the ankles' polish; 31 %
    and 35 % at eb30ba8: her shoes were trimmed from the silhouette as halo and the model's feet
    were as broad as her build); hip 5th–95th percentiles within −28…+30°, knee −10…+69°
    (normal walking: about −15…+35° and 0…70° from the pelvis, some 10° less for the hip from
    the vertical; before, knee to +88°)."""
    video = shared_data() / "video" / "sidewalk_indoor.mp4"
    if not video.exists():
        pytest.skip(f"real video not found at {video} (set GAITRS_SHARED_DATA)")
    result = gaitrs("track", video, "-o", "out", "--quiet", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["frames"] == 401 and summary["body_model"]["stature"] == pytest.approx(385, rel=0.03)
    passes = [p for p in summary["passes"] if p["frames"][1] - p["frames"][0] >= 30]
    assert [(p["motion"], p["facing"]) for p in passes] == [(-1, -1), (1, -1)]
    forward, backward = passes
    assert forward["frames"][0] <= 30 and 160 <= forward["frames"][1] < backward["frames"][0] <= 195
    assert 320 <= backward["frames"][1] <= 360
    assert forward["facing_share"] >= 0.97 and backward["facing_share"] >= 0.97
    for walk_pass in passes:
        for side in ("l", "r"):
            hip, knee = walk_pass["angle_ranges"][f"hip_{side}"], walk_pass["angle_ranges"][f"knee_{side}"]
            assert -30 <= hip[0] and hip[1] <= 32 and hip[1] - hip[0] >= 25, (walk_pass["frames"], side, hip)
            assert -12 <= knee[0] and knee[1] <= 71 and knee[1] - knee[0] >= 40, (walk_pass["frames"], side, knee)
    with open(tmp_path / "out" / "pose.csv", newline="") as table:
        rows = {int(row["frame"]): row for row in csv.DictReader(table)}
    for walk_pass in passes:
        assert ankle_at_limit(rows, walk_pass["frames"]) <= 0.15, walk_pass["frames"]
        assert knee_jag(rows, walk_pass["frames"]) <= 6.5, walk_pass["frames"]
    assert summary["smoothing"]["cutoff_hz"] == 6.0
    # periodic: each hip and knee repeats at her stride, 31–32 frames (1.05 s), in both passes
    # (the stride windows' span; autocorrelation 0.47–0.64 forward, 0.34–0.48 backward)
    for frames in ((55, 157), (188, 328)):
        for column in ("hip_l", "hip_r", "knee_l", "knee_r"):
            lag, correlation = periodicity(rows, frames, column)
            assert 29 <= lag <= 35 and correlation >= 0.3, (frames, column, lag, correlation)
    assert wrong_leg_ahead(rows, STRIDE_WINDOWS["forward"], +1) <= 5
    assert wrong_leg_ahead(rows, STRIDE_WINDOWS["backward"], None) <= 15
