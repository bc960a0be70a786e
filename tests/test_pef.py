"""The pose evaluation function from Python: on synthetic frames, its errors and its checks."""

import cv2
import numpy as np
import pytest

import gaitrs
from gaitrs import BodyModel, Camera, InvalidInputError, Pose, synth

CAMERA = Camera(384, 288)
MODEL = BodyModel(200)


def sobel_edges(image, mask, threshold=40.0):
    """Edges of the masked image, as the tracker will see them: Sobel magnitude above a threshold."""
    grey = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY).astype(np.float32) * (mask > 0)
    magnitude = np.hypot(cv2.Sobel(grey, cv2.CV_32F, 1, 0), cv2.Sobel(grey, cv2.CV_32F, 0, 1))
    return (magnitude > threshold).astype(np.uint8)


@pytest.fixture(scope="module")
def frame():
    """A clean synthetic frame (no noise, no blur) at right heel strike, when the far arm swings
    clear of the torso; its true pose."""
    walker = synth.Walker(stature=200, x0=192.0, phase=0.0)
    shot = next(synth.render_sequence(walker, synth.Scene(noise=0.0, blur=0.0), frames=1))
    return shot.mask, sobel_edges(shot.image, shot.mask), shot.pose


def test_the_truth_scores_low_and_every_offset_higher(frame):
    mask, edges, truth = frame
    at_truth = gaitrs.evaluate(mask, edges, truth, MODEL, CAMERA)
    assert at_truth.region_error == 0.0
    assert at_truth.boundary_error < 0.6
    assert at_truth.score < 0.03
    for dx in [1, 2, 3, 5]:
        moved = gaitrs.evaluate(mask, edges, truth.replace(x=truth.x + dx), MODEL, CAMERA)
        assert moved.score > at_truth.score + 0.01 * dx
    for joint in gaitrs.JOINT_NAMES:
        for delta in [-15, -5, 5, 15]:
            turned = truth.replace(**{joint: getattr(truth, joint) + delta})
            assert gaitrs.evaluate(mask, edges, turned, MODEL, CAMERA).score > at_truth.score, (joint, delta)


def test_facing_the_wrong_way_scores_worse(frame):
    mask, edges, truth = frame
    right = gaitrs.evaluate(mask, edges, truth, MODEL, CAMERA, direction=1).score
    left = gaitrs.evaluate(mask, edges, truth, MODEL, CAMERA, direction=-1).score
    assert left > right + 0.05


def test_parts_carry_their_errors_and_forces(frame):
    mask, edges, truth = frame
    evaluation = gaitrs.evaluate(mask, edges, truth.replace(x=truth.x + 4), MODEL, CAMERA)
    assert set(evaluation.parts) == set(gaitrs.PART_NAMES)
    thigh = evaluation.parts["thigh_r"]
    assert thigh.boundary_pixels > 50 and 0 < thigh.boundary_error <= 10
    # The model is 4 px right of the walker: across the thigh's axis, its forces pull it left.
    points = gaitrs.landmarks(MODEL, truth, CAMERA)
    axis = np.subtract(points["knee_r"], points["hip_r"])
    across = np.array([-axis[1], axis[0]]) / np.linalg.norm(axis)
    for force in (thigh.force, thigh.boundary_force, thigh.region_force):
        pull = np.dot(force, across) * across
        assert pull[0] < -0.5, force
    assert evaluation.body.score == evaluation.score


def test_the_same_inputs_give_the_same_outputs_bit_for_bit(frame):
    mask, edges, truth = frame
    pose = truth.replace(x=truth.x + 2, knee_r=truth.knee_r + 7)
    a, b = (gaitrs.evaluate(mask, edges, pose, MODEL, CAMERA) for _ in range(2))
    assert (a.score, a.boundary_error, a.region_error) == (b.score, b.boundary_error, b.region_error)
    assert all(a.parts[name].force == b.parts[name].force for name in gaitrs.PART_NAMES)
    observation = gaitrs.Observation(mask, edges)
    assert observation.evaluate(pose, MODEL, CAMERA).score == a.score


def test_non_contiguous_arrays_are_read_as_they_look(frame):
    mask, edges, truth = frame
    wide_mask, wide_edges = np.zeros((288, 768), np.uint8), np.zeros((288, 768), np.uint8)
    wide_mask[:, ::2], wide_edges[:, ::2] = mask, edges
    strided = gaitrs.evaluate(wide_mask[:, ::2], wide_edges[:, ::2], truth, MODEL, CAMERA)
    assert strided.score == gaitrs.evaluate(mask, edges, truth, MODEL, CAMERA).score


def test_config_changes_the_weights(frame):
    mask, edges, truth = frame
    pose = truth.replace(x=truth.x + 3)
    boundary_only = gaitrs.evaluate(mask, edges, pose, MODEL, CAMERA, config=gaitrs.PefConfig(alpha_body=0.0))
    assert boundary_only.score == pytest.approx(boundary_only.boundary_error / 10.0)
    with pytest.raises(InvalidInputError, match="alpha_leg"):
        gaitrs.PefConfig(alpha_leg=1.5)
    with pytest.raises(InvalidInputError, match="mu"):
        gaitrs.PefConfig(mu=float("nan"))


@pytest.mark.parametrize(
    "mask, edges, message",
    [
        (np.zeros((288, 384), np.float64), np.zeros((288, 384), np.uint8), "mask must be a 2-D uint8"),
        (np.zeros((288, 384), np.uint8), np.zeros((288, 384, 3), np.uint8), "edges must be a 2-D uint8"),
        (np.zeros((288, 384), np.uint8), np.zeros((288, 383), np.uint8), "mask is"),
        ([[0, 1]], np.zeros((1, 2), np.uint8), "mask must be a 2-D uint8"),
        (np.zeros((0, 384), np.uint8), np.zeros((0, 384), np.uint8), "1 to"),
    ],
)
def test_bad_arrays_raise_a_clear_error(mask, edges, message):
    with pytest.raises(InvalidInputError, match=message):
        gaitrs.evaluate(mask, edges, Pose(192, 150), MODEL, CAMERA)


def test_a_frame_of_another_size_than_the_camera_is_refused():
    mask = np.zeros((240, 352), np.uint8)
    with pytest.raises(InvalidInputError, match="camera"):
        gaitrs.evaluate(mask, mask, Pose(192, 150), MODEL, CAMERA)


def test_configs_pickle():
    import pickle

    config = gaitrs.PefConfig(mu=8.0, alpha_arm=0.5)
    assert pickle.loads(pickle.dumps(config)) == config
    track = gaitrs.TrackConfig(passes=3, pef=config)
    back = pickle.loads(pickle.dumps(track))
    assert back == track and back.pef.mu == 8.0
