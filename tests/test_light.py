"""A sudden change of the light: frames matched to the background's (gaitrs.light), and the
segmentation through one."""

import numpy as np
import pytest

from gaitrs import synth
from gaitrs.light import TOLERANCE, light_gain, match_light, match_samples
from gaitrs.silhouette import Segmenter


@pytest.fixture(scope="module")
def walk():
    return list(synth.render_sequence(synth.Walker(stature=120), synth.Scene(320, 200, seed=7), frames=40))


def dim(image, gain):
    return np.clip(np.rint((image.astype(np.float32) + 1) * gain - 1), 0, 255).astype(np.uint8)


@pytest.mark.parametrize("gain", [0.5, 0.8, 1.3])
def test_a_frame_in_another_light_is_matched_to_the_background(walk, gain):
    frame, background = walk[10].image, synth.background(synth.Scene(320, 200, seed=7))
    changed = dim(frame, gain)
    assert light_gain(changed, background) == pytest.approx(np.full(3, gain), rel=0.02)
    matched = match_light(changed, background)
    lit = frame < 255 / max(gain, 1)  # not clipped by the brighter light
    assert np.abs(matched.astype(int) - frame)[lit].mean() < 1.0


def test_a_frame_in_the_same_light_is_left_as_it_is(walk):
    background = synth.background(synth.Scene(320, 200, seed=7))
    frame = walk[20].image
    assert np.all(np.abs(light_gain(frame, background) - 1) < TOLERANCE / 3)
    assert match_light(frame, background) is frame
    for blank in (0, 128, 255):  # a black, grey or white frame shows no scene to match
        flat = np.full_like(frame, blank)
        assert match_light(flat, background) is flat


def test_the_background_of_samples_in_two_lights_is_that_of_one(walk):
    frames = [shot.image for shot in walk]
    steady = Segmenter.from_frames(frames[::2])
    changed = Segmenter.from_frames([dim(image, 0.6) if i > 12 else image for i, image in enumerate(frames[::2])])
    assert np.abs(changed.background.astype(int) - steady.background).mean() < 1.5
    assert changed.threshold == pytest.approx(steady.threshold, rel=0.5)
    assert len(match_samples(frames[:1])) == 1


def test_a_dimmed_frame_gives_the_walker_s_silhouette(walk):
    segmenter = Segmenter.from_frames([shot.image for shot in walk[::2]])
    for shot in walk[5::10]:
        mask, edges = segmenter(dim(shot.image, 0.6))
        truth = shot.mask > 0
        found = mask > 0
        assert (found & truth).sum() / (found | truth).sum() > 0.8
        assert edges.any()
