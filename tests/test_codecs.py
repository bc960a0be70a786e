"""`gaitrs track` reads the codecs phones and the web use: one synthetic walk (fixtures/, made by
tools/make_codec_fixtures.py with FFmpeg's libx264 and libvpx-vp9, as OpenCV's wheels cannot
encode H.264) tracked from an H.264 and a VP9 mp4, its poses against the truth it was rendered
from. MJPG avi and mp4v are tracked in tests/test_frames.py and tests/test_track_cli.py."""

import json
import subprocess
import sys
from pathlib import Path

import cv2
import numpy as np
import pytest

from gaitrs.posecsv import read_pose_csv

FIXTURES = Path(__file__).resolve().parent.parent / "fixtures"


@pytest.mark.parametrize(("name", "codec"), [("walk_h264.mp4", "h264"), ("walk_vp9.mp4", "VP90")])
def test_an_h264_and_a_vp9_video_are_tracked(tmp_path, name, codec):
    video = FIXTURES / name
    capture = cv2.VideoCapture(str(video))
    assert int(capture.get(cv2.CAP_PROP_FOURCC)).to_bytes(4, "little").decode() == codec
    capture.release()
    result = subprocess.run([sys.executable, "-m", "gaitrs", "track", str(video), "-o", "out", "--quiet"],
                            cwd=tmp_path, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert (summary["frames"], summary["fps"], summary["size"]) == (50, 25.0, [320, 240])
    found, truth = read_pose_csv(tmp_path / "out" / "pose.csv"), read_pose_csv(FIXTURES / "walk_truth.csv")
    assert all(row.pose is not None for row in found)
    error = {name: float(np.median([abs(getattr(f.pose, name) - getattr(t.pose, name)) for f, t in zip(found, truth)]))
             for name in ("hip_r", "knee_r", "hip_l", "knee_l")}
    pelvis = np.median([np.hypot(f.pose.x - t.pose.x, f.pose.y - t.pose.y) for f, t in zip(found, truth)])
    # measured: H.264 near hip / knee 0.55 / 0.98°, far 0.91 / 1.58°, pelvis 0.44 px; VP9 0.56 / 1.49°,
    # 1.03 / 1.73°, 0.46 px (medians over the 50 frames)
    assert error["hip_r"] < 2 and error["knee_r"] < 2.5, error  # the near side (facing right)
    assert error["hip_l"] < 3 and error["knee_l"] < 3.5, error
    assert pelvis < 1.5
