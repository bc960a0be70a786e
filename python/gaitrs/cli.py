"""The ``gaitrs`` command.

``gaitrs demo`` runs the main job on an embedded default: it renders a synthetic walker (real
walking motion on the project's body model) and writes the video and its ground truth.
``gaitrs synth`` renders a synthetic sequence with the walker and scene you choose.

Errors print one line to stderr and exit with status 2; nothing is left half-written.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from gaitrs import __version__, gait_cycles, synth
from gaitrs.errors import GaitrsError

__all__ = ["main"]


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


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="gaitrs", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"gaitrs {__version__}")
    commands = parser.add_subparsers(dest="command", required=True)
    demo = commands.add_parser("demo", help="render and write a synthetic walking sequence, no input needed")
    demo.add_argument("-o", "--output", type=Path, default=Path("gaitrs-demo"), help="output folder")
    made = commands.add_parser("synth", help="render a synthetic walking sequence of your choosing")
    made.add_argument("-o", "--output", type=Path, required=True, help="output folder")
    _synth_arguments(made)
    return parser


def _size(text: str) -> tuple[int, int]:
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise GaitrsError(f"--size must be WIDTHxHEIGHT, got {text!r}") from None
    return width, height


def _run_synth(arguments: argparse.Namespace) -> synth.SequenceFiles:
    width, height = _size(arguments.size)
    walker = synth.Walker(arguments.stature, arguments.width, arguments.gait, arguments.direction)
    scene = synth.Scene(width, height, arguments.fps, noise=arguments.noise, seed=arguments.seed)
    return synth.write_sequence(arguments.output, walker, scene, arguments.frames, masks=arguments.masks)


def _run_demo(arguments: argparse.Namespace) -> synth.SequenceFiles:
    return synth.write_sequence(arguments.output, synth.Walker(), synth.Scene(), masks=True)


def _report(files: synth.SequenceFiles) -> None:
    print(f"wrote {files.frames} frames of a synthetic walker to {files.video.parent}/")
    print(f"  video         {files.video}")
    print(f"  ground truth  {files.truth}")
    print(f"  description   {files.description}")
    if files.masks is not None:
        print(f"  silhouettes   {files.masks}/")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``gaitrs`` command; returns the exit status."""
    arguments = _parser().parse_args(argv)
    run = {"demo": _run_demo, "synth": _run_synth}[arguments.command]
    try:
        _report(run(arguments))
    except (GaitrsError, OSError) as error:
        print(f"gaitrs {arguments.command}: error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
