"""MediaPipe Pose (legacy ``mp.solutions.pose``, model complexity 1) on side-view videos, written
as gaitrs's ``pose.csv`` so that the same code scores both (method.md §7).

Runs INSIDE the peer's own virtual environment (mediapipe 0.10.21, numpy < 2; made by
``mediapipe_peer.ensure_venv``), so it imports neither gaitrs nor anything beside itself.

    python mediapipe_pose.py --out DIR VIDEO:FACING [VIDEO:FACING ...] [--overlays DIR]
    python mediapipe_pose.py --selftest

For each video it writes ``DIR/<stem>/pose.csv`` and ``DIR/<stem>/peer.json`` (inference
seconds, frames per second, counts). FACING is +1 when the walker faces image right, −1 left.

Angles follow the contract: for a segment from p to q, φ = atan2(d·(qx − px), qy − py) in
degrees (from straight down, + with the distal end forward, d the facing), in image pixels
(x·width, y·height of MediaPipe's normalized landmarks). MediaPipe's own LEFT_*/RIGHT_* labels
give ``_l``/``_r``. The pelvis is the midpoint of its two hip landmarks.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from types import SimpleNamespace

COLUMNS = ("frame", "time_s", "x", "y", "hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r",
           "shoulder_l", "elbow_l", "shoulder_r", "elbow_r", "pef", "status")
"""gaitrs's pose.csv header (gaitrs.posecsv.POSE_COLUMNS)."""

VALID_RANGES = {"hip": (-90.0, 150.0), "knee": (-30.0, 170.0), "ankle": (-90.0, 90.0),
                "shoulder": (-120.0, 200.0), "elbow": (-30.0, 170.0)}
"""The angles a gaitrs Pose may hold, degrees (crates/body/src/joint.rs, ``Joint::range``);
``read_pose_csv`` rejects a row outside them, so angles are clipped into them (and counted)."""

DEFAULT_FPS = 25.0
"""The frame rate taken when a container gives none (gaitrs.frames.DEFAULT_FPS)."""

LANDMARKS = {"shoulder": 11, "elbow": 13, "wrist": 15, "hip": 23, "knee": 25, "ankle": 27,
             "heel": 29, "foot_index": 31}
"""MediaPipe's LEFT_* landmark indices; each RIGHT_* one is the next index."""


def phi(p: tuple[float, float], q: tuple[float, float], facing: int) -> float:
    """Angle of the segment p → q from straight down, degrees, + when q is forward of p."""
    return math.degrees(math.atan2(facing * (q[0] - p[0]), q[1] - p[1]))


def wrap(angle: float) -> float:
    """``angle`` in degrees wrapped into (−180, 180]."""
    wrapped = math.fmod(angle, 360.0)
    wrapped += 360.0 if wrapped <= -180.0 else -360.0 if wrapped > 180.0 else 0.0
    return wrapped


def side_angles(points: dict[str, tuple[float, float]], facing: int) -> dict[str, float]:
    """One side's five joint angles (wrapped, not clipped) from its landmarks in pixels."""
    thigh, shank = phi(points["hip"], points["knee"], facing), phi(points["knee"], points["ankle"], facing)
    foot = phi(points["heel"], points["foot_index"], facing)
    arm, forearm = phi(points["shoulder"], points["elbow"], facing), phi(points["elbow"], points["wrist"], facing)
    raw = {"hip": thigh, "knee": thigh - shank, "ankle": foot - shank - 90.0, "shoulder": arm, "elbow": forearm - arm}
    return {joint: wrap(angle) for joint, angle in raw.items()}


def pose_fields(landmarks, width: int, height: int, facing: int) -> tuple[list[float], int]:
    """The pose.csv numbers ``x, y, hip_l … elbow_r`` from MediaPipe's 33 normalized landmarks,
    and how many angles had to be clipped into VALID_RANGES."""
    def side(offset: int) -> dict[str, tuple[float, float]]:
        return {name: (landmarks[i + offset].x * width, landmarks[i + offset].y * height)
                for name, i in LANDMARKS.items()}

    left, right = side(0), side(1)
    angles_l, angles_r = side_angles(left, facing), side_angles(right, facing)
    order = [(angles_l, "hip"), (angles_l, "knee"), (angles_l, "ankle"), (angles_r, "hip"), (angles_r, "knee"),
             (angles_r, "ankle"), (angles_l, "shoulder"), (angles_l, "elbow"), (angles_r, "shoulder"),
             (angles_r, "elbow")]
    fields = [(left["hip"][0] + right["hip"][0]) / 2, (left["hip"][1] + right["hip"][1]) / 2]
    clipped = 0
    for angles, joint in order:
        low, high = VALID_RANGES[joint]
        fields.append(min(max(angles[joint], low), high))
        clipped += not low <= angles[joint] <= high
    return fields, clipped


def csv_row(frame: int, time_s: float, fields: list[float] | None) -> str:
    """One pose.csv line formatted as gaitrs.posecsv writes it (3 decimals, 6 for time, empty
    fields and ``no person`` without a pose, ``pef`` always empty)."""
    pose = [f"{v:.3f}" for v in fields] if fields is not None else [""] * 12
    return ",".join([str(frame), f"{time_s:.6f}", *pose, "", "tracked" if fields is not None else "no person"])


def track_video(video: Path, facing: int, out: Path, overlays: Path | None = None) -> dict:
    """Run a new MediaPipe Pose over every frame of ``video``; write ``out/pose.csv`` and return
    the timing and counts (also written to ``out/peer.json``)."""
    import cv2
    import mediapipe as mp

    capture = cv2.VideoCapture(str(video))
    if not capture.isOpened():
        raise FileNotFoundError(f"cannot open video {video}")
    fps = capture.get(cv2.CAP_PROP_FPS)
    fps = fps if math.isfinite(fps) and 0 < fps <= 1000 else DEFAULT_FPS
    out.mkdir(parents=True, exist_ok=True)
    lines, inference_s, with_pose, clipped, frame = [",".join(COLUMNS)], 0.0, 0, 0, 0
    started = time.perf_counter()
    with mp.solutions.pose.Pose(static_image_mode=False, model_complexity=1, smooth_landmarks=True,
                                enable_segmentation=False, min_detection_confidence=0.5,
                                min_tracking_confidence=0.5) as pose:
        while True:
            ok, bgr = capture.read()
            if not ok:
                break
            rgb = cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB)
            tick = time.perf_counter()
            result = pose.process(rgb)
            inference_s += time.perf_counter() - tick
            fields = None
            if result.pose_landmarks is not None:
                fields, clips = pose_fields(result.pose_landmarks.landmark, bgr.shape[1], bgr.shape[0], facing)
                with_pose, clipped = with_pose + 1, clipped + clips
                if overlays is not None and frame % 25 == 0:
                    draw_overlay(bgr, result.pose_landmarks, fields, overlays / f"{video.stem}_{frame:05d}.png")
            lines.append(csv_row(frame, frame / fps, fields))
            frame += 1
    capture.release()
    (out / "pose.csv").write_text("\n".join(lines) + "\n")
    report = {"video": str(video), "facing": facing, "frames": frame, "frames_with_pose": with_pose,
              "angles_clipped": clipped, "inference_s": round(inference_s, 3),
              "fps": round(frame / inference_s, 2) if inference_s > 0 else None,
              "wall_s": round(time.perf_counter() - started, 3), "mediapipe": mp.__version__}
    (out / "peer.json").write_text(json.dumps(report, indent=2) + "\n")
    return report


def draw_overlay(bgr, landmarks, fields: list[float], path: Path) -> None:
    """Save ``bgr`` with MediaPipe's skeleton (left side orange, right side blue) and the
    hip/knee angles it gives, for looking at by eye."""
    import cv2
    import mediapipe as mp

    image = bgr.copy()
    height, width = image.shape[:2]
    points = [(round(p.x * width), round(p.y * height)) for p in landmarks.landmark]
    for a, b in mp.solutions.pose.POSE_CONNECTIONS:
        same_side = a >= 11 and a % 2 == b % 2
        colour = ((0, 140, 255) if a % 2 else (255, 120, 0)) if same_side else (200, 200, 200)
        cv2.line(image, points[a], points[b], colour, 2)
    hip_l, knee_l, _, hip_r, knee_r = fields[2:7]
    text = f"L hip {hip_l:.0f} knee {knee_l:.0f} | R hip {hip_r:.0f} knee {knee_r:.0f}"
    cv2.putText(image, text, (5, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    path.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(path), image)


def selftest() -> None:
    """Check the angles on hand-made landmark sets for both facings: a straight limb gives 0, a
    thigh swung forward a positive hip, a knee bent back a positive knee, toes up a positive ankle,
    and MediaPipe's LEFT_* landmarks land in the ``_l`` columns."""
    for d in (1, -1):
        straight = {"hip": (100, 100), "knee": (100, 140), "ankle": (100, 180), "heel": (100, 185),
                    "foot_index": (100 + 20 * d, 185), "shoulder": (100, 40), "elbow": (100, 70),
                    "wrist": (100, 100)}
        angles = side_angles(straight, d)
        assert all(abs(a) < 1e-9 for a in angles.values()), (d, angles)
        swung = dict(straight, knee=(100 + 20 * d, 135), ankle=(100 + 40 * d, 170), elbow=(100 + 10 * d, 68),
                     wrist=(100 + 20 * d, 96))
        angles = side_angles(swung, d)
        assert 20 < angles["hip"] < 40 and abs(angles["knee"]) < 1e-9 and angles["shoulder"] > 0
        assert abs(angles["elbow"]) < 1e-9, (d, angles)
        bent = dict(straight, ankle=(100 - 20 * d, 175), heel=(100 - 25 * d, 180), foot_index=(100 - 5 * d, 182))
        angles = side_angles(bent, d)
        assert 20 < angles["knee"] < 40 and abs(angles["hip"]) < 1e-9, (d, angles)
        assert abs(side_angles(dict(straight, foot_index=(100 + 20 * d, 165)), d)["ankle"] - 45) < 1e-9
        left = {**straight, "knee": (100 + 20 * d, 135)}
        landmarks = [None] * 33
        for name, i in LANDMARKS.items():
            for offset, points in ((0, left), (1, straight)):
                landmarks[i + offset] = SimpleNamespace(x=points[name][0] / 200, y=points[name][1] / 100)
        fields, clipped = pose_fields(landmarks, 200, 100, d)
        assert fields[:2] == [100, 100] and fields[2] > 20 and fields[5] == 0 and clipped == 0, (d, fields)
    assert wrap(190) == -170 and wrap(-180) == 180 and wrap(540) == 180
    print("selftest passed")


def parse_video(text: str) -> tuple[Path, int]:
    """``VIDEO:FACING`` (facing 1, +1 or -1) as a path and ±1."""
    path, _, facing = text.rpartition(":")
    if not path or facing not in ("1", "+1", "-1"):
        raise argparse.ArgumentTypeError(f"expected VIDEO:FACING with FACING +1 or -1, got {text!r}")
    return Path(path), int(facing)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("videos", nargs="*", type=parse_video, metavar="VIDEO:FACING")
    parser.add_argument("--out", type=Path, help="output folder: OUT/<video stem>/pose.csv")
    parser.add_argument("--overlays", type=Path, help="also draw every 25th frame's landmarks here")
    parser.add_argument("--selftest", action="store_true", help="check the angle functions and stop")
    args = parser.parse_args(argv)
    if args.selftest:
        selftest()
        return 0
    if not args.videos or args.out is None:
        parser.error("give --out and at least one VIDEO:FACING")
    for video, facing in args.videos:
        report = track_video(video, facing, args.out / video.stem, args.overlays)
        print(f"{video.name}: {report['frames']} frames, {report['frames_with_pose']} with a pose, "
              f"{report['fps']} frames/s", file=sys.stderr, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
