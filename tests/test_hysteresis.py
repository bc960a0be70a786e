"""The background's noise (the LMedS scale) and the weak changes joined to the walker by it."""

import cv2
import numpy as np
import pytest

from gaitrs import InvalidInputError
from gaitrs.background import background_and_noise, background_from_frames, lmeds, lmeds_scale
from gaitrs.blobs import Blob
from gaitrs.hysteresis import WeakChanges
from gaitrs.silhouette import SegmentConfig, Segmenter


def noisy_wall(sigma: float, frames: int = 41, shape=(60, 80, 3), level: int = 120, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.clip(np.rint(level + sigma * rng.standard_normal((frames, *shape))), 0, 255).astype(np.uint8)


@pytest.mark.parametrize("sigma", [2.0, 4.0, 8.0])
def test_the_lmeds_scale_is_the_noises_deviation(sigma):
    location, scale = lmeds_scale(noisy_wall(sigma))
    # 41 samples in whole levels: the estimate's mean 6–15 % low (measured 0.85, 0.91, 0.94)
    assert 0.8 < scale.mean() / sigma < 1.05
    assert np.abs(location - 120).max() < 2 * sigma


def test_the_lmeds_scale_ignores_a_walker_in_a_fifth_of_the_samples():
    samples = noisy_wall(3.0)
    samples[:8] = 20  # a dark walker over the pixel in 8 of 41 frames
    _, scale = lmeds_scale(samples)
    assert 0.8 < scale.mean() / 3.0 < 1.4  # not the walker's 100 levels


def test_the_scale_is_the_same_from_either_path_and_nothing_from_one_sample():
    samples = noisy_wall(5.0, shape=(7, 9, 3))
    network, floats = lmeds_scale(samples), lmeds_scale(samples.astype(np.float32))
    assert np.array_equal(network[0], floats[0]) and np.allclose(network[1], floats[1], atol=1e-5)
    assert np.array_equal(lmeds(samples), network[0])
    background, noise = background_and_noise(list(samples))
    assert np.array_equal(background, background_from_frames(list(samples))) and np.allclose(noise, network[1])
    assert lmeds_scale(np.array([[7]], np.uint8))[1][0] == 0.0


def test_the_weak_ranges_are_the_noises_multiple_and_refuse_bad_noise():
    wall = np.full((10, 10, 3), 120, np.uint8)
    noise = np.full(wall.shape, 2.0, np.float32)
    noise[5, 5, 1] = 6.0  # one noisy pixel-channel: its neighbours take its noise too
    low, high = WeakChanges(multiple=3.0, least_change=3.0).ranges(wall, noise)
    assert low[0, 0].tolist() == [114] * 3 and high[0, 0].tolist() == [126] * 3
    assert (low[4, 6, 1], high[4, 6, 1]) == (102, 138) and low[4, 6, 0] == 114 and low[3, 6, 1] == 114
    quiet = WeakChanges(least_change=3.0).ranges(wall, np.zeros(wall.shape, np.float32))
    assert quiet[0][0, 0, 0] == 117 and quiet[1][0, 0, 0] == 123  # at least three levels
    for bad in (np.full(wall.shape, np.nan), np.full((10, 9, 3), 1.0), np.full(wall.shape, -1.0), np.full(wall.shape, "a")):
        with pytest.raises(InvalidInputError):
            WeakChanges().ranges(wall, bad)
    for bad in (dict(multiple=float("nan")), dict(least_area=0.0), dict(least_area=0.5, most_area=0.2), dict(reach=-1)):
        with pytest.raises(InvalidInputError):
            WeakChanges(**bad)


def walker_with_faint_legs(legs_change: int):
    """A grey wall with noise of two levels; a dark torso and head; legs lighter than the wall
    by ``legs_change`` levels; a soft blur over all. The frame, the truth and the background's
    samples."""
    wall = np.full((160, 120, 3), 128.0)
    truth = np.zeros(wall.shape[:2], np.uint8)
    cv2.ellipse(truth, (60, 22), (8, 10), 0, 0, 360, 255, -1)
    cv2.rectangle(truth, (48, 32), (72, 85), 255, -1)
    legs = np.zeros_like(truth)
    cv2.rectangle(legs, (50, 86), (58, 145), 255, -1)
    cv2.rectangle(legs, (62, 86), (70, 145), 255, -1)
    truth |= legs
    person = wall.copy()
    person[truth > 0] = (40, 50, 60)
    person[legs > 0] = 128 + legs_change
    rng = np.random.default_rng(1)
    blurred = cv2.GaussianBlur(person, (0, 0), 0.8)
    frame = np.clip(np.rint(blurred + 2.0 * rng.standard_normal(wall.shape)), 0, 255).astype(np.uint8)
    samples = [np.clip(np.rint(wall + 2.0 * rng.standard_normal(wall.shape)), 0, 255).astype(np.uint8) for _ in range(41)]
    return frame, truth, samples


def iou(a: np.ndarray, b: np.ndarray) -> float:
    a, b = a > 0, b > 0
    return float((a & b).sum() / (a | b).sum())


def test_legs_close_to_the_walls_colour_join_the_torso_and_the_rim_does_not():
    frame, truth, samples = walker_with_faint_legs(14)
    background, noise = background_and_noise(samples)
    threshold = 0.006  # set by noisier parts of the scene than these: ±19 levels at mid-grey
    strong = Segmenter(background, threshold, SegmentConfig(), None).silhouette(frame)
    joined = Segmenter(background, threshold, SegmentConfig(weak=WeakChanges()), noise).silhouette(frame)
    legs = truth[86:] > 0
    assert (strong[86:] > 0)[legs].mean() < 0.1  # the threshold alone loses the legs
    assert (joined[86:] > 0)[legs].mean() > 0.9
    assert iou(joined, truth) > 0.9 > 0.65 > iou(strong, truth)
    # the torso's outline no wider than without the weak changes: the blur's rim stays out
    torso = slice(35, 80)
    assert abs(int((joined[torso] > 0).sum()) - int((strong[torso] > 0).sum())) <= 0.02 * (strong[torso] > 0).sum()


def test_weak_regions_that_do_not_touch_the_walker_or_outweigh_her_stay_out():
    frame, truth, samples = walker_with_faint_legs(14)
    background, noise = background_and_noise(samples)
    changes = WeakChanges()
    unchanged = changes.ranges(np.clip(np.rint(background), 0, 255).astype(np.uint8), noise)
    torso = np.zeros(truth.shape, np.uint8)
    torso[10:86] = truth[10:86]
    blob = Blob(torso, cv2.boundingRect(torso), (60.0, 50.0))
    lit = frame.copy()
    lit[:, :40] = np.clip(lit[:, :40].astype(int) + 12, 0, 255).astype(np.uint8)  # a patch of light, far
    assert changes.join(blob, lit, unchanged).mask[:, :40].max() == 0
    beside = walker_with_faint_legs(0)[0]  # her legs unseen
    beside[:84, 73:] = np.clip(beside[:84, 73:].astype(int) + 12, 0, 255).astype(np.uint8)  # touching, twice her size
    assert changes.join(blob, beside, unchanged).mask[:, 74:].max() == 0
    assert changes.join(blob, frame, unchanged).mask[140:146].max() == 255  # legs as long as the torso and head
    assert changes.join(blob, np.clip(np.rint(background), 0, 255).astype(np.uint8), unchanged) is blob
