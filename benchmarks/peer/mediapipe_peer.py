"""MediaPipe Pose as a peer of gaitrs, called from the gaitrs environment.

MediaPipe 0.10.21 needs numpy < 2 and cannot share gaitrs's environment, so it gets its own
virtual environment, made once (:func:`ensure_venv`); :func:`run_mediapipe` runs
``mediapipe_pose.py`` there on a list of videos in one subprocess and returns the pose.csv of
each, which ``gaitrs.posecsv.read_pose_csv`` reads like gaitrs's own.

    python benchmarks/peer/mediapipe_peer.py [--venv PATH] [-o OUT VIDEO:FACING ...]

Without videos it only makes (or checks) the environment.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

__all__ = ["DEFAULT_VENV", "REQUIREMENTS", "ensure_venv", "run_mediapipe"]

REQUIREMENTS = ("mediapipe==0.10.21", "numpy==1.26.4", "opencv-contrib-python==4.11.0.86", "protobuf==4.25.9")
"""What the peer's environment holds (and pip resolves the rest): mediapipe 0.10.21 wants
numpy < 2, protobuf 4 and opencv-contrib-python; these are the versions checked to work."""

DEFAULT_VENV = Path.home() / ".cache" / "gaitrs" / "mediapipe-0.10.21-venv"
"""Where the environment goes unless ``path`` or ``GAITRS_PEER_VENV`` says otherwise."""

SCRIPT = Path(__file__).with_name("mediapipe_pose.py")
"""The script run inside the environment."""

_MARKER = "gaitrs-peer.json"
"""The file in the environment recording what it was made with and whether it is complete."""


def _marker(venv: Path) -> dict | None:
    """The marker of an environment made by :func:`ensure_venv`, or ``None``."""
    try:
        return json.loads((venv / _MARKER).read_text())
    except (OSError, ValueError):
        return None


def _run(*command: str | Path) -> None:
    subprocess.run([str(c) for c in command], check=True)


def ensure_venv(path: Path | None = None) -> Path:
    """Make the peer's virtual environment unless a complete one with :data:`REQUIREMENTS` is
    there already; return its python.

    ``path`` defaults to ``$GAITRS_PEER_VENV`` or :data:`DEFAULT_VENV`. An environment this
    function made with other requirements, or left incomplete, is made anew; anything else at
    ``path`` raises FileExistsError rather than being deleted. Takes about a minute (a ~100 MB
    download) the first time.
    """
    venv = Path(path or os.environ.get("GAITRS_PEER_VENV") or DEFAULT_VENV).expanduser()
    python = venv / "bin" / "python"
    marker = _marker(venv)
    if marker is not None and marker.get("complete") and marker.get("requirements") == list(REQUIREMENTS) \
            and python.exists():
        return python
    if venv.exists():
        if marker is None:
            raise FileExistsError(f"{venv} exists and was not made by ensure_venv: remove it or choose another path")
        shutil.rmtree(venv)
    if not (3, 9) <= sys.version_info[:2] <= (3, 12):
        raise RuntimeError(f"mediapipe 0.10.21 has wheels for Python 3.9-3.12, not {sys.version.split()[0]}")
    started = time.perf_counter()
    print(f"making MediaPipe's environment in {venv} ...", file=sys.stderr)
    _run(sys.executable, "-m", "venv", venv)
    (venv / _MARKER).write_text(json.dumps({"requirements": list(REQUIREMENTS), "complete": False}))
    _run(python, "-m", "pip", "install", "--quiet", "--no-input", *REQUIREMENTS)
    _run(python, SCRIPT, "--selftest")
    _run(python, "-c", "import mediapipe, pathlib; model = pathlib.Path(mediapipe.__file__).parent / "
         "'modules/pose_landmark/pose_landmark_full.tflite'; assert model.is_file(), model")
    seconds = round(time.perf_counter() - started, 1)
    (venv / _MARKER).write_text(json.dumps({"requirements": list(REQUIREMENTS), "complete": True,
                                            "made_in_s": seconds}, indent=2) + "\n")
    print(f"made in {seconds:.0f} s", file=sys.stderr)
    return python


def run_mediapipe(videos: list[tuple[Path, int]], out_dir: Path, venv_python: Path) -> dict[Path, Path]:
    """Run MediaPipe Pose on each ``(video, facing ±1)``, all in one subprocess of
    ``venv_python``; write ``out_dir/<stem>/pose.csv`` and beside it ``peer.json`` (inference
    seconds, frames per second, frames with a pose, angles clipped). Returns video → pose.csv.

    Raises FileNotFoundError for a missing video, ValueError for a facing other than ±1 or two
    videos with the same stem, and CalledProcessError when the subprocess fails.
    """
    stems = [Path(video).stem for video, _ in videos]
    if len(set(stems)) != len(stems):
        raise ValueError(f"videos must have distinct stems, got {stems}")
    for video, facing in videos:
        if facing not in (1, -1):
            raise ValueError(f"facing must be +1 or -1, got {facing} for {video}")
        if not Path(video).is_file():
            raise FileNotFoundError(f"no video at {video}")
    _run(venv_python, SCRIPT, "--out", out_dir, *(f"{Path(video).resolve()}:{facing:+d}" for video, facing in videos))
    return {Path(video): Path(out_dir) / Path(video).stem / "pose.csv" for video, _ in videos}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("videos", nargs="*", metavar="VIDEO:FACING", help="a video and its walker's facing, +1 or -1")
    parser.add_argument("-o", "--out", type=Path, help="output folder: OUT/<video stem>/pose.csv")
    parser.add_argument("--venv", type=Path, help=f"the environment (default $GAITRS_PEER_VENV or {DEFAULT_VENV})")
    args = parser.parse_args(argv)
    if args.videos and args.out is None:
        parser.error("give -o OUT with the videos")
    python = ensure_venv(args.venv)
    print(python)
    pairs = [(Path(video), int(facing)) for video, _, facing in (text.rpartition(":") for text in args.videos)]
    for csv in run_mediapipe(pairs, args.out, python).values() if pairs else ():
        print(csv)
    return 0


if __name__ == "__main__":
    sys.exit(main())
