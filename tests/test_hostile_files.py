"""``gaitrs track`` on hostile files, run as a user runs it: damaged and empty videos, folders of
mixed frames, output folders that cannot be written, a full disk (a tiny file-size limit), and
the same input twice. Each gets one clear line on stderr and no traceback; an error exits 2 and
writes nothing; input that is only partly usable exits 3 with every file written, complete up
to the last good frame and the truncation marked in summary.json; no file is half-written."""

import csv
import ctypes
import json
import os
import resource
import signal
import subprocess
import sys

import cv2
import numpy as np
import pytest

from gaitrs import synth
from gaitrs.posecsv import POSE_COLUMNS

OUTPUTS = ["angles.png", "overlay.mp4", "pose.csv", "pose.mot", "summary.json"]


def gaitrs(*arguments, cwd, preexec_fn=None, env=None):
    return subprocess.run([sys.executable, "-m", "gaitrs", "track", *map(str, arguments), "--quiet"], cwd=cwd,
                          capture_output=True, text=True, timeout=120, preexec_fn=preexec_fn,
                          env=None if env is None else os.environ | env)


def one_line(result) -> str:
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    return lines[0]


def nothing_written(folder, out="out"):
    return not (folder / out).exists() and not list(folder.glob(f".{out}.partial-*"))


def complete_rows(path):
    """pose.csv's rows, each checked whole: every column, a status, no NaN."""
    text = path.read_text()
    assert text.endswith("\n") and "nan" not in text.lower() and "inf" not in text.lower()
    with open(path, newline="") as table:
        rows = list(csv.reader(table))
    assert tuple(rows[0]) == POSE_COLUMNS
    assert all(len(row) == len(POSE_COLUMNS) and row[-1] for row in rows[1:])
    return rows[1:]


@pytest.fixture(scope="module")
def clip(tmp_path_factory):
    """A short synthetic walk as MJPG avi (whose frames decode independently) and as frames,
    and its tracking into ``out``."""
    folder = tmp_path_factory.mktemp("hostile")
    files = synth.write_sequence(folder / "seq", synth.Walker(stature=90), synth.Scene(160, 120, seed=2), frames=20)
    capture, images = cv2.VideoCapture(str(files.video)), []
    while (image := capture.read()[1]) is not None:
        images.append(image)
    writer = cv2.VideoWriter(str(folder / "walk.avi"), cv2.VideoWriter_fourcc(*"MJPG"), 25.0, (160, 120))
    for image in images:
        writer.write(image)
    writer.release()
    result = gaitrs("walk.avi", "-o", "out", cwd=folder)
    assert result.returncode == 0, result.stderr
    return folder, images


# --- damaged input ---------------------------------------------------------------------------


@pytest.mark.parametrize("damage", ["zero bytes", "header only", "random bytes", "an mp4 cut before its index"])
def test_a_video_that_does_not_open_is_one_line_exit_2_and_nothing_written(clip, tmp_path, damage):
    folder, _ = clip
    data = (folder / "seq" / "walk.mp4").read_bytes()
    content = {"zero bytes": b"", "header only": (folder / "walk.avi").read_bytes()[:200],
               "random bytes": np.random.default_rng(0).integers(0, 256, 20_000, dtype=np.uint8).tobytes(),
               "an mp4 cut before its index": data[: len(data) // 2]}[damage]
    (tmp_path / "bad.mp4").write_bytes(content)
    result = gaitrs("bad.mp4", "-o", "out", cwd=tmp_path)
    assert result.returncode == 2
    assert one_line(result) in ("gaitrs track: error: bad.mp4: not a video OpenCV can read (or damaged before its first "
                                "frame)", "gaitrs track: error: bad.mp4: the video holds no frames that decode")
    assert nothing_written(tmp_path)


def test_a_video_damaged_in_the_middle_is_tracked_up_to_the_damage_and_marked(clip, tmp_path):
    folder, images = clip
    data = bytearray((folder / "walk.avi").read_bytes())
    middle = len(data) // 2
    data[middle : middle + 4000] = bytes(4000)
    (tmp_path / "holed.avi").write_bytes(data)
    result = gaitrs("holed.avi", "-o", "out", cwd=tmp_path)
    assert result.returncode == 3
    line = one_line(result)
    assert line.startswith("gaitrs track: warning: holed.avi: decoding stopped at frame ") and "of 20" in line
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    stopped = summary["truncated"]["stopped_at"]
    assert 0 < stopped < len(images) and summary["truncated"]["expected"] == len(images)
    assert summary["warnings"] == [line.removeprefix("gaitrs track: warning: ")]
    rows = complete_rows(tmp_path / "out" / "pose.csv")
    assert [int(row[0]) for row in rows] == list(range(stopped)) == list(range(summary["frames"]))
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == OUTPUTS


def write_frames(folder, images):
    folder.mkdir()
    for i, image in enumerate(images):
        cv2.imwrite(str(folder / f"{i:03d}.png"), image)


@pytest.mark.parametrize("odd", ["another size", "not an image"])
def test_a_folder_is_tracked_up_to_its_first_odd_frame_and_marked(clip, tmp_path, odd):
    _, images = clip
    write_frames(tmp_path / "frames", images)
    if odd == "another size":
        cv2.imwrite(str(tmp_path / "frames" / "012.png"), cv2.resize(images[12], (150, 110)))
        reason = "(012.png) is 150×110, not the first frame's 160×120"
    else:
        (tmp_path / "frames" / "012.png").write_bytes(b"\x89PNG\r\n\x1a\n then nothing")
        reason = "(012.png) is not an image OpenCV can read"
    result = gaitrs("frames", "-o", "out", cwd=tmp_path)
    assert result.returncode == 3
    assert one_line(result) == f"gaitrs track: warning: frames: frame 12 of 20 {reason}; the frames before it were used"
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["truncated"] == {"stopped_at": 12, "expected": 20} and summary["frames"] == 12
    assert [int(row[0]) for row in complete_rows(tmp_path / "out" / "pose.csv")] == list(range(12))


def test_a_folder_whose_first_frame_does_not_read_is_an_error(clip, tmp_path):
    (tmp_path / "frames").mkdir()
    (tmp_path / "frames" / "000.png").write_bytes(b"")
    result = gaitrs("frames", "-o", "out", cwd=tmp_path)
    assert result.returncode == 2 and one_line(result).endswith("000.png: not an image OpenCV can read")
    assert nothing_written(tmp_path)


# --- output folders that cannot be written ---------------------------------------------------


def without_root_override():
    """For a subprocess: drop the capabilities that let root write anywhere (CAP_DAC_OVERRIDE,
    CAP_DAC_READ_SEARCH) from its bounding set, so that it meets permissions as a user does."""
    libc = ctypes.CDLL(None, use_errno=True)
    for capability in (1, 2):
        if libc.prctl(24, capability, 0, 0, 0) != 0:  # PR_CAPBSET_DROP
            raise OSError(ctypes.get_errno(), "prctl(PR_CAPBSET_DROP)")


def permissions_apply():
    if os.geteuid() != 0:
        return None
    probe = subprocess.run([sys.executable, "-c", "pass"], preexec_fn=without_root_override, capture_output=True)
    if probe.returncode != 0:
        pytest.skip("running as root without the capability to drop root's permission override")
    return without_root_override


def test_an_output_under_a_file_is_an_error(clip, tmp_path):
    folder, _ = clip
    (tmp_path / "notes").write_text("")
    result = gaitrs(folder / "walk.avi", "-o", "notes/out", cwd=tmp_path)
    assert result.returncode == 2
    assert one_line(result) == "gaitrs track: error: cannot make the output folder notes/out: notes is not a folder"


@pytest.mark.parametrize("where", ["read-only parent", "read-only folder"])
def test_an_unwritable_output_folder_is_an_error_before_any_work(clip, tmp_path, where):
    folder, _ = clip
    parent = tmp_path / "place"
    (parent / "out").mkdir(parents=True)
    (parent / "out" / "kept.txt").write_text("mine")
    (parent if where == "read-only parent" else parent / "out").chmod(0o555)
    try:
        result = gaitrs(folder / "walk.avi", "-o", "place/out", cwd=tmp_path, preexec_fn=permissions_apply())
    finally:
        parent.chmod(0o755)
        (parent / "out").chmod(0o755)
    assert result.returncode == 2
    assert one_line(result) == "gaitrs track: error: cannot write the output folder place/out (Permission denied)"
    assert sorted(p.name for p in parent.iterdir()) == ["out"]
    assert [p.name for p in (parent / "out").iterdir()] == ["kept.txt"]


# --- a full disk -----------------------------------------------------------------------------


def file_size_limit(size):
    """For a subprocess: a file-size limit of ``size`` bytes, a write past it failing with EFBIG
    (SIGXFSZ ignored) as on a full disk."""

    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (size, size))

    return limit


def test_a_full_disk_is_one_line_exit_2_and_nothing_written_whichever_file_it_stops(clip, tmp_path):
    """No room at all; then room for all but the overlay (written first, as frames are tracked;
    OpenCV's writer does not report a failed write, so the file is read back); then for all but
    each larger file in turn (the plot), which is the first write to fail."""
    folder, _ = clip
    sizes = {name: (folder / "out" / name).stat().st_size for name in OUTPUTS}
    overlay = sizes["overlay.mp4"]
    for limit in [0, overlay - 1, *(size - 1 for size in sorted(sizes.values()) if size > overlay)]:
        result = gaitrs(folder / "walk.avi", "-o", "out", cwd=tmp_path, preexec_fn=file_size_limit(limit))
        assert result.returncode == 2, (limit, result.stderr)
        line = one_line(result)
        assert line.startswith("gaitrs track: error: ") and ("no room to write the outputs for out (File too large" in line
                                                             or "could not be written whole" in line), line
        assert nothing_written(tmp_path), limit


# --- the same input, the same output -----------------------------------------------------------


def test_identical_input_gives_identical_files_whatever_the_threads(clip, tmp_path):
    folder, _ = clip
    first = folder / "out"
    single = {"OMP_NUM_THREADS": "1", "OPENCV_FOR_THREADS_NUM": "1"}
    for name, env in [("again", None), ("one_thread", single)]:
        result = gaitrs(folder / "walk.avi", "-o", name, cwd=tmp_path, env=env)
        assert result.returncode == 0, result.stderr
        for output in ("pose.csv", "pose.mot"):
            assert (tmp_path / name / output).read_bytes() == (first / output).read_bytes(), (name, output)
        summaries = [json.loads((path / "summary.json").read_text()) for path in (first, tmp_path / name)]
        for summary in summaries:
            del summary["seconds"], summary["cpu_seconds"], summary["input"]
        assert summaries[0] == summaries[1]

