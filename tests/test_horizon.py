"""The camera's horizon at the walker's hip height (gaitrs.horizon): where it is put, the floor
it is measured from, and the camera Tracker.track makes with it."""

import numpy as np
import pytest

import gaitrs
from gaitrs import horizon, synth


def test_the_level_camera_has_its_horizon_at_hip_height_over_the_floor():
    camera = horizon.level_camera(384, 288, floor=260.0, stature=170.0)
    assert camera.cy == pytest.approx(260.0 - horizon.HORIZON_HEIGHT * 170.0)
    default = gaitrs.Camera(384, 288)
    assert (camera.cx, camera.focal, camera.width, camera.height) == (default.cx, default.focal, 384, 288)


def test_the_floor_is_the_median_lowest_row_of_the_silhouettes_seen_whole():
    def mask(top: int, bottom: int) -> np.ndarray:
        m = np.zeros((100, 60), np.uint8)
        m[top : bottom + 1, 20:30] = 255
        return m

    frames = [mask(10, 80), mask(12, 82), mask(11, 95), mask(0, 70), mask(30, 99)]
    # the last two touch the image's top and bottom: a walker partly out of view
    assert horizon.floor_row(frames) == 82.0
    assert horizon.floor_row([mask(0, 50), np.zeros((100, 60), np.uint8)]) is None


def test_track_makes_a_level_camera_over_the_first_whole_walker():
    walker = synth.Walker(stature=150, width=1.1)
    shots = list(synth.render_sequence(walker, synth.Scene(), 30))
    frames = [(shot.mask, gaitrs.edge_map(shot.mask, shot.image)) for shot in shots]
    tracker = gaitrs.Tracker(stature=150.0)
    assert tracker.camera is None
    list(tracker.track(frames))
    first = next(mask for mask, _ in frames if horizon.floor_row([mask]) is not None)
    expected = horizon.floor_row([first]) - horizon.HORIZON_HEIGHT * 150.0
    assert tracker.camera.cy == pytest.approx(expected)
    # a camera given is kept
    given = gaitrs.Camera(*shots[0].mask.shape[::-1])
    kept = gaitrs.Tracker(stature=150.0, camera=given)
    list(kept.track(frames))
    assert kept.camera == given
