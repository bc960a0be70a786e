"""The overlay's drawing against the plain numpy one it replaced (kept here as the reference)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import gaitrs
from gaitrs._native import draw_label_outline
from gaitrs.overlay import _PALETTES, draw_outline


def reference_draw_outline(image, labels, facing):
    rows, cols = np.flatnonzero(labels.any(axis=1)), np.flatnonzero(labels.any(axis=0))
    if rows.size == 0:
        return
    y, h, x, w = rows[0], rows[-1] - rows[0] + 1, cols[0], cols[-1] - cols[0] + 1
    box = labels[max(y - 1, 0) : y + h + 1, max(x - 1, 0) : x + w + 1]
    edge = np.zeros(box.shape, bool)
    edge[:-1] |= box[:-1] != box[1:]
    edge[1:] |= box[1:] != box[:-1]
    edge[:, :-1] |= box[:, :-1] != box[:, 1:]
    edge[:, 1:] |= box[:, 1:] != box[:, :-1]
    edge &= box > 0
    region = image[max(y - 1, 0) : y + h + 1, max(x - 1, 0) : x + w + 1]
    region[edge] = _PALETTES[facing][box[edge]]


@settings(max_examples=300, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 40), st.integers(1, 40), st.sampled_from([1, -1]))
def test_the_outline_is_the_reference(seed, height, width, facing):
    rng = np.random.default_rng(seed)
    labels = np.zeros((height, width), np.uint8)
    for _ in range(rng.integers(0, 5)):
        y, x = rng.integers(0, height), rng.integers(0, width)
        labels[y : y + rng.integers(1, 20), x : x + rng.integers(1, 20)] = rng.integers(1, len(gaitrs.PART_NAMES) + 1)
    image = rng.integers(0, 256, (height, width, 3), dtype=np.uint8)
    expected = image.copy()
    reference_draw_outline(expected, labels, facing)
    draw_outline(image, labels, facing)
    np.testing.assert_array_equal(image, expected)


def test_a_rendered_walker_is_outlined_as_by_the_reference():
    model, camera = gaitrs.BodyModel(180), gaitrs.Camera(384, 288)
    for facing in (1, -1):
        labels = gaitrs.render(model, gaitrs.Pose(x=190, y=140, hip_r=25, knee_l=40, elbow_r=30), camera, facing)[1]
        image = np.full((288, 384, 3), 90, np.uint8)
        expected = image.copy()
        reference_draw_outline(expected, labels, facing)
        draw_outline(image, labels, facing)
        np.testing.assert_array_equal(image, expected)
        assert (image != 90).any()


def test_the_native_outline_refuses_what_it_cannot_draw_and_takes_any_layout():
    labels = np.zeros((6, 8), np.uint8)
    labels[1:4, 2:6] = 3
    palette = _PALETTES[1]
    for image, labels_, palette_ in (
        (np.zeros((6, 7, 3), np.uint8), labels, palette),  # another size
        (np.zeros((6, 8, 3), np.uint8), labels, palette[:, :2]),  # other channels
        (np.zeros((6, 8, 3), np.uint8), labels, palette[:3]),  # label 3 has no colour
        (np.zeros((6, 8, 3), np.uint8), labels.astype(np.int32), palette),
    ):
        with pytest.raises(gaitrs.InvalidInputError):
            draw_label_outline(image, labels_, palette_)
    with pytest.raises(TypeError):
        draw_label_outline(np.zeros((6, 8, 3), np.float32), labels, palette)
    wide = np.zeros((6, 16, 3), np.uint8)
    draw_label_outline(wide[:, ::2], labels[:, ::-1][:, ::-1], palette)  # strided views
    expected = np.zeros((6, 8, 3), np.uint8)
    reference_draw_outline(expected, labels, 1)
    np.testing.assert_array_equal(wide[:, ::2], expected)
    assert not wide[:, 1::2].any()


def test_the_status_line_names_the_joints_held_at_their_limit():
    from gaitrs.overlay import draw_status
    from gaitrs.results import FrameRecord

    record = FrameRecord(7, 0.28, gaitrs.Pose(100, 100), 0.05, "tracked", 1)
    plain, pinned = np.zeros((240, 640, 3), np.uint8), np.zeros((240, 640, 3), np.uint8)
    draw_status(plain, record)
    draw_status(pinned, record, ["ankle_r", "knee_l"])
    band = lambda image: int(np.flatnonzero(image[2].any(axis=1))[-1])  # the dark band's right end
    # the band is drawn (32, 32, 32): as wide as its text, which names the two joints
    assert band(pinned) > band(plain) + 100
