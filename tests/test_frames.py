"""Frame input: videos, folders of frames and of silhouettes, ranges, and bad inputs."""

import cv2
import numpy as np
import pytest

from gaitrs import InvalidInputError, synth
from gaitrs.frames import DEFAULT_FPS, open_frames

FRAMES = 12


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    """A short synthetic walk as MJPG avi (lossy but frame-exact to read back), with the
    same frames as a png folder and the true silhouettes."""
    out = tmp_path_factory.mktemp("walk")
    files = synth.write_sequence(out, synth.Walker(stature=120), synth.Scene(160, 120, fps=30.0), frames=FRAMES,
                                 video_name="walk.avi", masks=True)
    folder = out / "frames"
    folder.mkdir()
    capture = cv2.VideoCapture(str(files.video))
    for index in range(FRAMES):
        ok, image = capture.read()
        assert ok
        cv2.imwrite(str(folder / f"f{index}.png"), image)  # f10 must sort after f9
    return files, folder


def test_a_video_streams_every_frame_with_its_container_rate(walk):
    files, _ = walk
    source = open_frames(files.video)
    assert (source.kind, source.size, source.fps, len(source)) == ("video", (160, 120), 30.0, FRAMES)
    frames = list(source)
    assert [f.index for f in frames] == list(range(FRAMES))
    assert frames[3].time_s == pytest.approx(3 / 30)
    assert frames[0].image.shape == (120, 160, 3) and frames[0].image.dtype == np.uint8
    assert source.truncation is None
    assert len(list(source)) == FRAMES  # a second pass decodes again


def test_a_folder_of_frames_reads_as_the_video_in_natural_order(walk):
    files, folder = walk
    source = open_frames(folder)
    assert (source.kind, source.fps, len(source)) == ("frames", DEFAULT_FPS, FRAMES)
    for from_video, from_folder in zip(open_frames(files.video), source, strict=True):
        np.testing.assert_array_equal(from_video.image, from_folder.image)


@pytest.mark.parametrize("start, end", [(0, 3), (4, None), (9, 50)])
def test_a_range_keeps_the_frames_own_indices(walk, start, end):
    files, folder = walk
    expected = list(range(start, min(end or FRAMES, FRAMES)))
    for path in (files.video, folder):
        source = open_frames(path, start=start, end=end)
        frames = list(source)
        assert [f.index for f in frames] == expected and len(source) == len(expected)
        assert source.truncation is None
    whole = list(open_frames(files.video))
    np.testing.assert_array_equal(frames[0].image, whole[start].image)


@pytest.mark.parametrize("start", [0, 2])
def test_frames_at_some_positions_are_those_of_a_whole_pass(walk, tmp_path, start):
    files, folder = walk
    data = files.video.read_bytes()
    cut = tmp_path / "cut.avi"
    cut.write_bytes(data[: len(data) // 2])
    for path in (files.video, folder, cut):
        source = open_frames(path, start=start)
        whole = list(source)
        stopped = source.truncation
        wanted = {0, 3, 4, FRAMES - 1 - start}
        picked = list(source.frames_at(wanted))
        assert [f.index for f in picked] == [f.index for p, f in enumerate(whole) if p in wanted]
        for frame in picked:
            np.testing.assert_array_equal(frame.image, whole[frame.index - start].image)
        assert (source.truncation is None) == (stopped is None), path


def test_silhouettes_are_recognized_and_read_as_masks(walk):
    files, _ = walk
    source = open_frames(files.masks)
    assert source.kind == "silhouettes"
    frames = list(source)
    truth = cv2.imread(str(files.masks / "000005.png"), cv2.IMREAD_GRAYSCALE)
    assert frames[5].image.shape == (120, 160) and set(np.unique(frames[5].image)) == {0, 255}
    np.testing.assert_array_equal(frames[5].image, truth)


def test_zero_one_silhouettes_read_as_0_255(tmp_path):
    mask = np.zeros((20, 30), np.uint8)
    mask[5:15, 10:20] = 1
    cv2.imwrite(str(tmp_path / "a.png"), mask)
    (frame,) = open_frames(tmp_path)
    assert frame.image.max() == 255 and (frame.image > 0).sum() == 100


def test_a_truncated_video_yields_what_decodes_and_says_where_it_stopped(walk, tmp_path):
    files, _ = walk
    data = files.video.read_bytes()
    cut = tmp_path / "cut.avi"
    cut.write_bytes(data[: len(data) // 2])
    source = open_frames(cut)
    frames = list(source)
    assert 0 < len(frames) < FRAMES
    assert source.truncation is not None and source.truncation.stopped_at == len(frames)
    assert str(source.truncation).startswith(f"cut.avi: decoding stopped at frame {len(frames)} of {FRAMES}")
    whole = list(open_frames(files.video))
    # the frame the cut runs through may decode partly; those before it are whole
    np.testing.assert_array_equal(frames[-2].image, whole[len(frames) - 2].image)


def test_a_folder_stops_at_a_frame_of_another_size_or_one_that_does_not_read(tmp_path):
    for i in (1, 2, 4):
        cv2.imwrite(str(tmp_path / f"{i}.png"), np.zeros((10, 10, 3), np.uint8))
    cv2.imwrite(str(tmp_path / "3.png"), np.zeros((10, 12, 3), np.uint8))
    source = open_frames(tmp_path)
    assert [frame.index for frame in source] == [0, 1]
    assert (source.truncation.stopped_at, source.truncation.expected) == (2, 4)
    assert str(source.truncation) == (f"{tmp_path.name}: frame 2 of 4 (3.png) is 12×10, not the first frame's 10×10; "
                                      "the frames before it were used")
    (tmp_path / "3.png").write_bytes(b"not a png")
    assert [frame.index for frame in source] == [0, 1]
    assert "(3.png) is not an image OpenCV can read" in str(source.truncation)


def test_bad_inputs_raise_one_clear_error(walk, tmp_path):
    files, folder = walk
    (tmp_path / "notes.txt").write_text("not a video")
    empty = tmp_path / "empty"
    empty.mkdir()
    cases = [
        (dict(path=tmp_path / "missing.mp4"), "no such file"),
        (dict(path=tmp_path / "notes.txt"), "not a video OpenCV can read"),
        (dict(path=empty), "holds no"),
        (dict(path=files.video, start=FRAMES), f"no frames from {FRAMES} on"),
        (dict(path=folder, start=5, end=5), "0 <= start < end"),
        (dict(path=folder, kind="movie"), "kind must be"),
        (dict(path=folder, kind="video"), "is a folder"),
        (dict(path=folder, fps=float("nan")), "fps must be positive"),
        (dict(path=folder, fps=1e-300), "fps must be positive, 0.01 to 10000"),
    ]
    for arguments, message in cases:
        with pytest.raises(InvalidInputError, match=message):
            open_frames(**arguments)


def test_an_explicit_rate_overrides_the_container(walk):
    files, folder = walk
    assert open_frames(files.video, fps=12.5).fps == 12.5
    assert open_frames(folder, fps=50).fps == 50
