"""Write fixtures/walk_h264.mp4 and fixtures/walk_vp9.mp4: one synthetic walk (gaitrs.synth, 320×240,
25 frames/s, a walker 150 px tall, 50 frames) encoded as H.264 and as VP9, the two codecs phones
and web video use, with its true poses in fixtures/walk_truth.csv: what tests/test_codecs.py
tracks to show that `gaitrs track` reads both.

OpenCV's wheels cannot encode H.264 (no encoder is bundled), so the fixtures are made once, with
PyAV's FFmpeg (libx264, libvpx-vp9), and committed; PyAV is not a dependency of gaitrs:

    python -m pip install av && python tools/make_codec_fixtures.py
"""

from __future__ import annotations

from pathlib import Path

import av
import cv2

from gaitrs import synth
from gaitrs.posecsv import PoseRow, write_pose_csv

FIXTURES = Path(__file__).resolve().parent.parent / "fixtures"
SCENE = synth.Scene(320, 240, fps=25.0, seed=5)
WALKER = synth.Walker(stature=150, gait="cgm23", direction=1)
FRAMES = 50
CODECS = {"walk_h264.mp4": ("libx264", {"crf": "18", "preset": "slow"}),
          "walk_vp9.mp4": ("libvpx-vp9", {"crf": "24", "b": "0", "row-mt": "1"})}


def main() -> None:
    FIXTURES.mkdir(exist_ok=True)
    shots = list(synth.render_sequence(WALKER, SCENE, FRAMES))
    for name, (codec, options) in CODECS.items():
        with av.open(str(FIXTURES / name), "w") as container:
            stream = container.add_stream(codec, rate=int(SCENE.fps), options=options)
            stream.width, stream.height, stream.pix_fmt = SCENE.width, SCENE.height, "yuv420p"
            for shot in shots:
                rgb = cv2.cvtColor(shot.image, cv2.COLOR_BGR2RGB)
                container.mux(stream.encode(av.VideoFrame.from_ndarray(rgb, format="rgb24")))
            container.mux(stream.encode())
        print(f"{name}: {(FIXTURES / name).stat().st_size} bytes")
    write_pose_csv(FIXTURES / "walk_truth.csv", [PoseRow(s.index, s.time_s, s.pose, None, s.status) for s in shots])


if __name__ == "__main__":
    main()
