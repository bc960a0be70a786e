"""The body model through the Python API: construction, validation, rendering, landmarks."""

import math
import pickle

import numpy as np
import pytest

import gaitrs
from gaitrs import BodyModel, Camera, InvalidInputError, Pose, render

CAMERA = Camera(384, 288)
MODEL = BodyModel(stature=200)
WALKING = dict(hip_l=-12, knee_l=8, ankle_l=6, hip_r=22, knee_r=48, ankle_r=-4,
               shoulder_l=18, elbow_l=30, shoulder_r=-15, elbow_r=12)


def phi(frm, to, direction):
    """The contract's segment angle of an image vector: degrees from down, + forward."""
    return math.degrees(math.atan2(direction * (to[0] - frm[0]), to[1] - frm[1]))


def test_version_is_the_crate_version():
    assert gaitrs.__version__ == "0.1.0"


def test_pose_takes_the_contract_names_and_gives_them_back():
    pose = Pose(x=10.5, y=20.25, **WALKING)
    assert pose.knee_r == 48 and pose.x == 10.5
    assert list(pose.to_dict()) == ["x", "y", *gaitrs.JOINT_NAMES]
    assert pose.to_dict()["shoulder_l"] == 18
    assert pose.replace(knee_r=10.0).knee_r == 10.0
    assert pickle.loads(pickle.dumps(pose)) == pose
    assert Pose(1, 2) == Pose(x=1, y=2, **{name: 0.0 for name in gaitrs.JOINT_NAMES})


@pytest.mark.parametrize("bad", [dict(x=math.nan, y=0), dict(x=0, y=math.inf), dict(x=0, y=0, knee_l=400),
                                 dict(x=0, y=0, hip_r=-math.nan), dict(x=1e9, y=0)])
def test_bad_poses_raise_a_clear_value_error(bad):
    with pytest.raises(InvalidInputError) as info:
        Pose(**bad)
    assert isinstance(info.value, ValueError)
    assert any(key in str(info.value) for key in bad)


def test_unknown_fields_and_types_are_refused():
    with pytest.raises(TypeError):
        Pose(x=0, y=0, knee=3)
    with pytest.raises(TypeError):
        Pose(x="left", y=0)
    with pytest.raises(TypeError):
        Pose(1, 2).replace(elbow=4)


@pytest.mark.parametrize("bad", [dict(stature=math.nan), dict(stature=2), dict(stature=200, width=0),
                                 dict(stature=200, width=math.inf)])
def test_bad_models_raise(bad):
    with pytest.raises(InvalidInputError):
        BodyModel(**bad)


@pytest.mark.parametrize("bad", [(0, 10), (-5, 10), (10, 10**6), (384, 288, -1.0), (384, 288, math.nan)])
def test_bad_cameras_raise(bad):
    with pytest.raises((InvalidInputError, OverflowError)):
        Camera(*bad)


def test_camera_defaults_are_a_normal_lens_at_the_image_centre():
    assert (CAMERA.focal, CAMERA.cx, CAMERA.cy) == (480.0, 191.5, 143.5)
    assert pickle.loads(pickle.dumps(CAMERA)) == CAMERA
    assert pickle.loads(pickle.dumps(MODEL)) == MODEL


def test_render_returns_uint8_mask_and_labels():
    mask, labels = render(MODEL, Pose(x=192, y=150, **WALKING), CAMERA)
    assert mask.shape == labels.shape == (288, 384)
    assert mask.dtype == labels.dtype == np.uint8
    assert set(np.unique(mask)) == {0, 255}
    np.testing.assert_array_equal(mask > 0, labels > 0)
    assert set(np.unique(labels)) == set(range(len(gaitrs.PART_NAMES) + 1))
    # Roughly a person: 200 rows tall, a few thousand pixels.
    rows = np.flatnonzero(mask.any(axis=1))
    assert 195 <= rows[-1] - rows[0] + 1 <= 205
    assert 3000 < (mask > 0).sum() < 12000


def test_render_refuses_a_bad_direction():
    with pytest.raises(InvalidInputError, match="direction"):
        render(MODEL, Pose(1, 2), CAMERA, direction=0)


def test_facing_left_mirrors_facing_right_with_sides_exchanged():
    pose = Pose(x=CAMERA.cx, y=150, **WALKING)
    swapped = {}
    for name, value in WALKING.items():
        swapped[name[:-1] + ("r" if name.endswith("l") else "l")] = value
    right, _ = render(MODEL, pose, CAMERA, 1)
    left, _ = render(MODEL, Pose(x=CAMERA.cx, y=150, **swapped), CAMERA, -1)
    np.testing.assert_array_equal(right[:, ::-1], left)
    # Without the exchange the masks differ: the near leg is another leg.
    unswapped, _ = render(MODEL, pose, CAMERA, -1)
    assert (unswapped[:, ::-1] != right).sum() > 100


def test_the_near_side_is_the_right_one_when_facing_right():
    pose = Pose(x=192, y=150)
    names = gaitrs.PART_NAMES
    for direction, near, far in [(1, "shank_r", "shank_l"), (-1, "shank_l", "shank_r")]:
        _, labels = render(MODEL, pose, CAMERA, direction)
        visible = {name: int((labels == names.index(name) + 1).sum()) for name in (near, far)}
        assert visible[near] > 4 * visible[far], (direction, visible)


@pytest.mark.parametrize("direction", [1, -1])
def test_landmarks_measure_back_the_pose_angles(direction):
    rng = np.random.default_rng(7)
    for _ in range(50):
        angles = dict(zip(gaitrs.JOINT_NAMES, rng.uniform(-25, 60, 10)))
        pose = Pose(x=float(rng.uniform(0, 384)), y=float(rng.uniform(0, 288)), **angles)
        p = gaitrs.landmarks(MODEL, pose, CAMERA, direction)
        for side in "lr":
            thigh, shank = phi(p[f"hip_{side}"], p[f"knee_{side}"], direction), phi(p[f"knee_{side}"], p[f"ankle_{side}"], direction)
            foot = phi(p[f"heel_{side}"], p[f"toe_{side}"], direction)
            arm, forearm = phi(p[f"shoulder_{side}"], p[f"elbow_{side}"], direction), phi(p[f"elbow_{side}"], p[f"wrist_{side}"], direction)
            measured = {"hip": thigh, "knee": thigh - shank, "ankle": foot - shank - 90, "shoulder": arm, "elbow": forearm - arm}
            for joint, value in measured.items():
                value = (value + 180.0) % 360.0 - 180.0
                assert value == pytest.approx(angles[f"{joint}_{side}"], abs=1e-6), (joint, side)
        midpoint = np.add(p["hip_l"], p["hip_r"]) / 2
        np.testing.assert_allclose(midpoint, (pose.x, pose.y), atol=1e-9)


def test_place_on_floor_puts_the_lowest_pixel_on_the_floor_row():
    for angles in [{}, WALKING]:
        pose = gaitrs.place_on_floor(MODEL, Pose(x=192, y=0, **angles), CAMERA, floor_row=270.0)
        mask, _ = render(MODEL, pose, CAMERA)
        lowest = np.flatnonzero(mask.any(axis=1))[-1]
        # The near foot, nearer the camera than the walking plane, meets the floor a little lower.
        assert 269 <= lowest <= 274, lowest
