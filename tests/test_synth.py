"""Synthetic sequences: the video, the ground truth and their agreement with the model."""

import json

import cv2
import numpy as np
import pytest

import gaitrs
from gaitrs import synth
from gaitrs.posecsv import POSE_COLUMNS, read_pose_csv


@pytest.fixture(scope="module")
def sequence(tmp_path_factory):
    out = tmp_path_factory.mktemp("walk")
    walker = synth.Walker(stature=150, gait="rajagopal", direction=-1)
    return synth.write_sequence(out, walker, synth.Scene(352, 240, seed=5), masks=True), walker


def test_the_truth_has_the_contract_columns_and_one_row_per_frame(sequence):
    files, _ = sequence
    header = files.truth.read_text().splitlines()[0]
    assert header == ",".join(POSE_COLUMNS)
    assert header == ("frame,time_s,x,y,hip_l,knee_l,ankle_l,hip_r,knee_r,ankle_r,"
                      "shoulder_l,elbow_l,shoulder_r,elbow_r,pef,status")
    rows = read_pose_csv(files.truth)
    assert [row.frame for row in rows] == list(range(files.frames))
    assert all(row.status == "visible" for row in rows)
    assert rows[1].time_s == pytest.approx(1 / 25)


def test_the_video_decodes_to_the_frames_written(sequence):
    files, _ = sequence
    capture = cv2.VideoCapture(str(files.video))
    frames = []
    while True:
        ok, frame = capture.read()
        if not ok:
            break
        frames.append(frame)
    assert len(frames) == files.frames
    assert frames[0].shape == (240, 352, 3)


def test_the_walker_moves_the_way_it_faces_at_the_stated_speed(sequence):
    files, walker = sequence
    rows = read_pose_csv(files.truth)
    xs = np.array([row.pose.x for row in rows])
    steps = np.diff(xs)
    assert np.all(steps < 0)
    # truth.csv holds three decimals
    np.testing.assert_allclose(steps, -walker.speed() / 25, atol=2e-3)
    description = json.loads(files.description.read_text())
    assert description["frames"] == files.frames and description["walker"]["direction"] == -1


def test_the_truth_is_what_was_drawn(sequence):
    """The silhouette in each frame is the model rendered at the true pose, and the walker
    stands out from the background in the video."""
    files, walker = sequence
    rows = read_pose_csv(files.truth)
    model, camera = gaitrs.BodyModel(walker.stature), synth.Scene(352, 240).camera()
    capture = cv2.VideoCapture(str(files.video))
    for row in rows[::7]:
        capture.set(cv2.CAP_PROP_POS_FRAMES, row.frame)
        ok, frame = capture.read()
        assert ok
        mask = cv2.imread(str(files.masks / f"{row.frame:06d}.png"), cv2.IMREAD_GRAYSCALE)
        expected, _ = gaitrs.render(model, row.pose, camera, walker.direction)
        rendered = gaitrs.render(model, row.pose.replace(x=round(row.pose.x, 3)), camera, walker.direction)[0]
        assert (mask != expected).sum() <= 10
        assert (rendered != expected).sum() <= 10
        grey = cv2.cvtColor(frame, cv2.COLOR_BGR2GRAY).astype(float)
        body, rest = grey[mask > 0], grey[mask == 0]
        assert abs(body.mean() - rest.mean()) > 20


def test_real_motion_drives_the_angles():
    walker = synth.Walker(stature=180, gait="cgm23", phase=0.0)
    poses = synth.trajectory(walker, synth.Scene(), 60)
    knee = np.array([p.knee_r for p in poses])
    cycle = gaitrs.gait_cycles.load("cgm23")
    phase = np.arange(60) / 25 * walker.cycles_per_second()
    np.testing.assert_allclose(knee, cycle.joint("knee_r", phase), atol=1e-9)
    assert knee.max() - knee.min() > 45


def test_feet_stay_on_the_floor():
    scene = synth.Scene(seed=2)
    for frame in synth.render_sequence(synth.Walker(stature=200), scene, frames=30):
        lowest = np.flatnonzero(frame.mask.any(axis=1))[-1]
        assert abs(lowest - scene.floor()) <= 4


def test_noise_and_seed_make_frames_differ_and_repeat():
    scene = synth.Scene(noise=5.0, seed=11)
    a = next(synth.render_sequence(synth.Walker(), scene, frames=1)).image
    b = next(synth.render_sequence(synth.Walker(), scene, frames=1)).image
    c = next(synth.render_sequence(synth.Walker(), synth.Scene(noise=5.0, seed=12), frames=1)).image
    np.testing.assert_array_equal(a, b)
    assert (a != c).mean() > 0.5


def test_a_walker_leaving_the_image_is_marked():
    scene = synth.Scene()
    walker = synth.Walker(stature=150, x0=300.0)
    statuses = [frame.status for frame in synth.render_sequence(walker, scene, frames=60)]
    assert statuses[0] == "visible" and "partial" in statuses and statuses[-1] == "outside"


@pytest.mark.parametrize("bad", [dict(direction=0), dict(gait="moonwalk"), dict(stature=3.0)])
def test_bad_walkers_raise(bad, tmp_path):
    with pytest.raises(gaitrs.InvalidInputError):
        synth.write_sequence(tmp_path, synth.Walker(**bad), frames=2)
    assert not any(tmp_path.iterdir())


def test_an_unknown_video_format_writes_nothing(tmp_path):
    with pytest.raises(gaitrs.InvalidInputError, match="video must end"):
        synth.write_sequence(tmp_path, frames=2, video_name="walk.gif")
    assert not any(tmp_path.iterdir())


def test_a_walker_may_walk_a_gait_cycle_of_its_own(tmp_path):
    from gaitrs.recognition.gallery import varied_cycle

    cycle = varied_cycle(gaitrs.gait_cycles.load("rajagopal"), np.random.default_rng(0), "own")
    walker = synth.Walker(stature=120, gait=cycle, cadence=100.0)
    files = synth.write_sequence(tmp_path, walker, synth.Scene(352, 240), frames=4)
    rows = read_pose_csv(files.truth)
    expected = cycle.angles(np.arange(4) / 25 * 100 / 120)
    assert rows[3].pose.knee_r == pytest.approx(expected[3, 4], abs=1e-3)
    assert json.loads(files.description.read_text())["walker"]["gait"] == "own"
