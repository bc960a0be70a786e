"""The ``gaitrs`` command.

``gaitrs track INPUT -o OUTDIR`` tracks the walker in a video, a folder of frames or a folder
of silhouettes and writes pose.csv, summary.json, an overlay video, angles.png and pose.mot
(:mod:`gaitrs.pipeline`). ``gaitrs demo`` runs the whole pipeline on an embedded default: it
renders a synthetic walker (real walking motion on the project's body model), tracks it and
says how far the angles are from the truth. ``gaitrs synth`` renders a synthetic sequence with
the walker and scene you choose. ``gaitrs recognize TRACK_DIR … --labels LABELS.csv -o OUTDIR``
identifies and verifies walkers from the folders ``gaitrs track`` wrote and writes report.json,
cmc.png and roc.png (:mod:`gaitrs.recognition.command`).

Exit status: 0 done; 3 done with a warning (a truncated video, whose frames that decode were
tracked; a folder with a frame of another size or one that does not read, tracked up to it; no
person in any frame; a sequence without a whole gait cycle left out of recognition, or no body
model to give static features): every file was written and one line per warning went to stderr;
2 an error (no such input, not a video, no frames, a person too small to fit, no labels file or
a sequence without a label, a bad argument, an output folder that cannot be written, no room on
the disk, a bug): one line on stderr and nothing written; 130 interrupted (Ctrl-C): nothing
written. No file is ever left half-written. The report on stdout is said only while someone
reads it (:mod:`gaitrs._say`): ``gaitrs track … | head -1`` still exits with the job's status.
FFmpeg's and OpenCV's own messages about a damaged file or a failed write are silenced, as the
line gaitrs prints says what happened; set ``OPENCV_FFMPEG_LOGLEVEL`` (e.g. to 16) or
``OPENCV_LOG_LEVEL`` (e.g. to ``WARNING``) to see them, and ``GAITRS_TRACEBACK=1`` for the
traceback of a bug.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from gaitrs import __version__, batch, gait_cycles, synth
from gaitrs._quiet import silence_opencv
from gaitrs._say import say
from gaitrs.accuracy import joint_errors
from gaitrs.errors import GaitrsError
from gaitrs.frames import KINDS
from gaitrs.observe import DEFAULT_RESIZE
from gaitrs.pipeline import TrackOptions, TrackResult, track_video
from gaitrs.posecsv import read_pose_csv
from gaitrs.recognition import command as recognition
from gaitrs.results import EMPTY_STATUSES
from gaitrs.smoothing import CUTOFF_HZ

__all__ = ["EXIT_ERROR", "EXIT_INTERRUPTED", "EXIT_WARNING", "main"]

EXIT_ERROR = 2
"""Exit status after an error: nothing was written."""

EXIT_WARNING = 3
"""Exit status when every file was written but a warning was printed."""

EXIT_INTERRUPTED = 130
"""Exit status after Ctrl-C (128 + SIGINT, as shells report it): nothing was written."""

_MOTIONS = {1: "moving right", -1: "moving left", 0: "not moving across the image"}
_FACINGS = {1: "facing right", -1: "facing left", 0: "facing unknown"}


def _synth_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--stature", type=float, default=200.0, help="walker's stature in pixels (default 200)")
    parser.add_argument("--width", type=float, default=1.0, help="build factor of the body model (default 1)")
    parser.add_argument("--gait", choices=gait_cycles.available(), default="cgm23", help="real gait cycle to walk")
    parser.add_argument("--direction", type=int, choices=(1, -1), default=1, help="+1 walks image right, -1 left")
    parser.add_argument("--size", default="384x288", help="image WIDTHxHEIGHT (default 384x288)")
    parser.add_argument("--fps", type=float, default=25.0, help="frames per second (default 25)")
    parser.add_argument("--frames", type=int, default=None, help="frame count (default: one crossing)")
    parser.add_argument("--noise", type=float, default=3.0, help="sensor noise SD in grey levels (default 3)")
    parser.add_argument("--seed", type=int, default=0, help="seed of textures and noise")
    parser.add_argument("--masks", action="store_true", help="also write the true silhouettes as PNG")


def _track_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", type=Path, help="a video, a folder of frames or a folder of silhouettes")
    parser.add_argument("-o", "--output", type=Path, required=True, help="output folder")
    parser.add_argument("--start", type=int, default=0, help="first frame to track (default 0)")
    parser.add_argument("--end", type=int, default=None, help="frame to stop before (default: the last)")
    parser.add_argument("--kind", choices=KINDS, default="auto", help="what INPUT is (default: auto)")
    parser.add_argument("--fps", type=float, default=None, help="frames per second (default: the input's)")
    parser.add_argument("--stature", type=float, default=None,
                        help="the person's stature in pixels, with the generic build (default: both fitted)")
    parser.add_argument("--resize", type=int, default=DEFAULT_RESIZE, metavar="WIDTH",
                        help=f"downscale wider frames to WIDTH before segmentation; 0 keeps the size (default {DEFAULT_RESIZE})")
    parser.add_argument("--smooth", type=float, default=CUTOFF_HZ, metavar="HZ",
                        help=f"low-pass the written angles at HZ (zero-lag Butterworth); 0 writes them as fitted "
                             f"(default {CUTOFF_HZ:g})")
    parser.add_argument("--no-overlay", dest="overlay", action="store_false", help="write no overlay video")
    parser.add_argument("--no-plot", dest="plot", action="store_false", help="draw no angles.png")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="gaitrs", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"gaitrs {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)
    track = commands.add_parser("track", help="joint-angle curves from a video of a person walking")
    _track_arguments(track)
    demo = commands.add_parser("demo", help="render a synthetic walker and track it, no input needed")
    demo.add_argument("-o", "--output", type=Path, default=Path("gaitrs-demo"), help="output folder")
    demo.add_argument("--quiet", action="store_true", help="no progress bars")
    made = commands.add_parser("synth", help="render a synthetic walking sequence of your choosing")
    made.add_argument("-o", "--output", type=Path, required=True, help="output folder")
    _synth_arguments(made)
    batch.add_parser(commands)
    recognition.add_parser(commands)
    return parser


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise GaitrsError(f"--size must be WIDTHxHEIGHT, got {text!r}") from None
    return width, height


def _run_synth(arguments: argparse.Namespace) -> list[str]:
    width, height = _size(arguments.size)
    walker = synth.Walker(arguments.stature, arguments.width, arguments.gait, arguments.direction)
    scene = synth.Scene(width, height, arguments.fps, noise=arguments.noise, seed=arguments.seed)
    _report_sequence(synth.write_sequence(arguments.output, walker, scene, arguments.frames, masks=arguments.masks))
    return []


def _report_sequence(files: synth.SequenceFiles) -> None:
    say(f"wrote {files.frames} frames of a synthetic walker to {files.video.parent}/")
    say(f"  video         {files.video}")
    say(f"  ground truth  {files.truth}")
    say(f"  description   {files.description}")
    if files.masks is not None:
        say(f"  silhouettes   {files.masks}/")


def _report_tracking(result: TrackResult) -> None:
    summary = result.summary
    width, height = summary["size"]
    say(f"tracked {summary['frames']} frames of {summary['input']} ({width}×{height}, {summary['fps']:g} frames/s) "
        f"into {result.out_dir}/")
    for number, walk in enumerate(result.passes, start=1):
        posed = sum(count for status, count in walk.statuses.items() if status not in EMPTY_STATUSES)
        say(f"  pass {number}: frames {walk.first}–{walk.last}, {_MOTIONS[walk.motion]}, {_FACINGS[walk.facing]}, "
            f"{posed} frames with a pose")
    for role, label in [("pose", "angles table"), ("angles", "angle curves"), ("overlay", "overlay video"),
                        ("mot", "OpenSim motion"), ("summary", "summary")]:
        if role in result.files:
            say(f"  {label:<15} {result.files[role]}")


def _options(arguments: argparse.Namespace) -> TrackOptions:
    return TrackOptions(arguments.start, arguments.end, arguments.kind, arguments.fps, arguments.stature,
                        arguments.resize, progress=not arguments.quiet, smooth=arguments.smooth,
                        overlay=arguments.overlay, plot=arguments.plot)


def _run_track(arguments: argparse.Namespace) -> list[str]:
    result = track_video(arguments.input, arguments.output, _options(arguments))
    _report_tracking(result)
    return result.warnings


def _run_demo(arguments: argparse.Namespace) -> list[str]:
    walker = synth.Walker()
    files = synth.write_sequence(arguments.output, walker, synth.Scene(), masks=True)
    _report_sequence(files)
    result = track_video(files.video, arguments.output, TrackOptions(progress=not arguments.quiet))
    _report_tracking(result)
    errors = joint_errors(read_pose_csv(result.files["pose"]), read_pose_csv(files.truth), walker.direction)
    say(f"against {files.truth}:")
    say(errors.table())
    return result.warnings


def _message(error: Exception) -> str:
    """One line for an error: gaitrs's own as they are, an OS error without its errno."""
    if isinstance(error, GaitrsError) or not isinstance(error, OSError) or not error.strerror:
        return str(error)
    return f"{error.strerror}: {error.filename}" if error.filename else error.strerror


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``gaitrs`` command; returns the exit status."""
    silence_opencv()  # see the module doc
    arguments = _parser().parse_args(argv)
    run = {"track": _run_track, "demo": _run_demo, "synth": _run_synth, "batch": batch.run,
           "recognize": recognition.execute}[arguments.command]
    try:
        warnings = run(arguments)
    except (GaitrsError, OSError) as error:
        print(f"gaitrs {arguments.command}: error: {_message(error)}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt:
        print(f"gaitrs {arguments.command}: interrupted; no file was left half-written", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as error:  # a bug: one line all the same, and nothing written
        if os.environ.get("GAITRS_TRACEBACK"):
            raise
        print(f"gaitrs {arguments.command}: internal error: {type(error).__name__}: {error} (a bug: please report "
              "it; GAITRS_TRACEBACK=1 shows where); no file was left half-written", file=sys.stderr)
        return EXIT_ERROR
    for warning in warnings:
        print(f"gaitrs {arguments.command}: warning: {warning}", file=sys.stderr)
    return EXIT_WARNING if warnings else 0


if __name__ == "__main__":
    sys.exit(main())
