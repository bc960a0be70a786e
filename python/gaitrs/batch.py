"""``gaitrs batch INPUT_DIR -o OUTPUT_DIR``: every video and frame folder in a tree, tracked.

:func:`find_inputs` walks ``INPUT_DIR`` for the inputs ``gaitrs track`` takes: every file
ending in one of :data:`VIDEO_SUFFIXES`, and every folder holding frames or silhouettes
(:data:`gaitrs.frames.IMAGE_SUFFIXES`; its subfolders are searched too). Hidden files and
folders and the output folder, if it lies inside, are passed over. Each input ``REL`` (its
path below ``INPUT_DIR``) is tracked by :func:`gaitrs.track_video` into ``OUTPUT_DIR/REL/``,
with the same files as ``gaitrs track``.

*Resume.* ``summary.json`` is the last file moved into an output folder (:mod:`gaitrs._staging`),
so an output folder holding it is finished and is skipped; any other input is tracked (again).
Staging folders a killed run left beside the output folders are removed first. Failed inputs are
tried again on every run. Delete an output folder to have it redone.

*Where.* Locally, a pool of ``workers`` processes (:mod:`gaitrs._pool`), each tracking one input
at a time (with as many workers as cores each runs its stages in turn, ``TrackOptions.threaded``
false: the pool alone keeps the cores busy, and more threads would only contend for them; but
the last inputs, which some worker will outlast, in threads); or,
given a scheduler's address, on an existing Dask cluster (``pip install 'gaitrs[cluster]'``),
whose workers must have gaitrs installed and see the input and output folders at the same paths
(a shared file system).

*Index.* ``OUTPUT_DIR/index.csv`` (:data:`INDEX_COLUMNS`), one row per input in the tree's order,
written whole at the end (also after Ctrl-C): ``status`` is ``done`` (tracked by this run),
``skipped`` (finished by an earlier one), ``failed`` (``message`` says why; it never stops the
others) or ``not run`` (interrupted first); ``message`` also holds a finished input's warnings.
"""

from __future__ import annotations

import argparse
import csv
import glob
import json
import os
import re
import shutil
import sys
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

from tqdm import tqdm

from gaitrs import _pool
from gaitrs._atomic import atomic_path
from gaitrs._pool import Job, Outcome
from gaitrs._say import say
from gaitrs.errors import GaitrsError, InvalidInputError
from gaitrs.frames import IMAGE_SUFFIXES
from gaitrs.observe import DEFAULT_RESIZE
from gaitrs.pipeline import TrackOptions
from gaitrs.smoothing import CUTOFF_HZ

__all__ = ["INDEX_COLUMNS", "VIDEO_SUFFIXES", "BatchResult", "add_parser", "find_inputs", "run", "run_batch"]

VIDEO_SUFFIXES = (".mp4", ".avi", ".mov", ".mkv", ".webm", ".m4v", ".mpg", ".mpeg", ".wmv", ".gif")
"""File endings taken for videos (case aside); whether OpenCV decodes one is found by trying."""

INDEX_COLUMNS = ("input", "output", "status", "frames", "seconds", "message")
"""The columns of ``index.csv``: the input's and its output folder's paths relative to
``INPUT_DIR`` and ``OUTPUT_DIR``, the status, frames tracked, seconds the tracking took, and a
failure's error or a finished input's warnings (one line, ``; `` between warnings)."""

INDEX_NAME = "index.csv"
"""The index's file name in ``OUTPUT_DIR``."""


@dataclass(frozen=True)
class BatchResult:
    """What :func:`run_batch` did: each input (relative path) with its outcome, in the tree's
    order, and the index's path."""

    outcomes: list[tuple[Path, Outcome]]
    index: Path

    def count(self, status: str) -> int:
        """How many inputs have ``status``."""
        return sum(outcome.status == status for _, outcome in self.outcomes)

    @property
    def warned(self) -> bool:
        """Whether an input failed or a finished one carries a warning."""
        return any(outcome.status == "failed" or outcome.message for _, outcome in self.outcomes)


def _natural_key(path: Path) -> list[list[int | str]]:
    return [[int(part) if part.isdigit() else part.lower() for part in re.split(r"(\d+)", name)] for name in path.parts]


def find_inputs(root: Path, exclude: Path | None = None) -> list[Path]:
    """The inputs below ``root`` (see the module doc) as paths relative to it, in natural order;
    ``root`` itself is ``Path(".")`` when it holds frames. ``exclude`` is a folder passed over."""
    skip = exclude.resolve() if exclude is not None else None
    found = []
    for folder, subfolders, names in os.walk(root):
        here = Path(folder)
        subfolders[:] = [name for name in subfolders if not name.startswith(".") and (here / name).resolve() != skip]
        names = [name for name in names if not name.startswith(".")]
        relative = here.relative_to(root)
        if any(Path(name).suffix.lower() in IMAGE_SUFFIXES for name in names):
            found.append(relative)
        found += [relative / name for name in names if Path(name).suffix.lower() in VIDEO_SUFFIXES]
    return sorted(found, key=_natural_key)


def _remove_leftovers(output: Path) -> None:
    """Delete the staging folders a killed run left beside ``output`` (:mod:`gaitrs._staging`)."""
    for leftover in output.parent.glob(f".{glob.escape(output.name)}.partial-*"):
        shutil.rmtree(leftover, ignore_errors=True)


def _finished(output: Path) -> Outcome | None:
    """The outcome recorded in a finished output folder's ``summary.json``, else ``None``."""
    try:
        summary = json.loads((output / "summary.json").read_text())
        return Outcome("skipped", int(summary["frames"]), float(summary["seconds"]["total"]),
                       "; ".join(summary.get("warnings", [])))
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _write_index(path: Path, rows: Sequence[tuple[Path, Path, Outcome]]) -> None:
    with atomic_path(path) as temporary, open(temporary, "w", newline="") as out:
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(INDEX_COLUMNS)
        for source, output, outcome in rows:
            frames = "" if outcome.frames is None else outcome.frames
            seconds = "" if outcome.seconds is None else f"{outcome.seconds:.3f}"
            writer.writerow([source.as_posix(), output.as_posix(), outcome.status, frames, seconds, outcome.message])


def run_batch(input_dir: str | os.PathLike[str], output_dir: str | os.PathLike[str],
              options: TrackOptions = TrackOptions(), workers: int | None = None, scheduler: str | None = None,
              progress: bool = False, threaded: bool | None = None) -> BatchResult:
    """Track every input below ``input_dir`` into ``output_dir`` (see the module doc) with
    ``workers`` local processes (``None``: one per core) or on the Dask cluster whose scheduler
    is at ``scheduler``; write the index. ``threaded`` overrides ``options.threaded`` (``None``:
    each input's stages in threads on a cluster or with fewer workers than cores, in turn with
    as many workers as cores, where the pool alone keeps the cores busy, but for the last
    ``workers`` inputs, :func:`gaitrs._pool.run_local`'s ``tail_threaded``). Ctrl-C stops the
    workers' jobs (their files are not kept), writes the index and raises
    :class:`KeyboardInterrupt`.

    Raises :class:`gaitrs.InvalidInputError` when ``input_dir`` is no folder or holds no input,
    :class:`gaitrs.GaitrsError` when the cluster cannot be reached or Dask is not installed."""
    root, out = Path(input_dir).absolute(), Path(output_dir).absolute()
    if not root.is_dir():
        raise InvalidInputError(f"{input_dir}: no such folder")
    if out.exists() and not out.is_dir():
        raise InvalidInputError(f"{output_dir} exists and is not a folder")
    if out.resolve() == root.resolve():
        raise InvalidInputError(f"the output folder must not be the input folder ({input_dir}); a folder inside it will do")
    inputs = find_inputs(root, exclude=out)
    if not inputs:
        raise InvalidInputError(f"{input_dir}: no video ({', '.join(VIDEO_SUFFIXES)}) or folder of frames in it")
    client = _pool.connect(scheduler) if scheduler is not None else None
    workers = workers or _pool.cores()
    tail_threaded = threaded is None and client is None
    if threaded is None:
        threaded = client is not None or workers < _pool.cores()
    options = replace(options, threaded=threaded)
    outcomes: dict[int, Outcome] = {}
    jobs: dict[int, Job] = {}
    for number, relative in enumerate(inputs):
        _remove_leftovers(out / relative)
        if (done := _finished(out / relative)) is not None:
            outcomes[number] = done
        else:
            jobs[number] = Job(root / relative, out / relative, options)
    bar = tqdm(total=len(jobs), desc="batch", unit="input", leave=False, disable=not progress)

    def report(number: int, outcome: Outcome) -> None:
        if outcome.status == "interrupted":
            return
        outcomes[number] = outcome
        bar.update()
        if outcome.status == "failed":
            tqdm.write(f"gaitrs batch: failed: {inputs[number].as_posix()}: {outcome.message}", file=sys.stderr)

    out.mkdir(parents=True, exist_ok=True)
    try:
        with bar:
            if client is not None:
                _pool.run_on_cluster(jobs, client, report)
            else:
                _pool.run_local(jobs, workers, report, tail_threaded=tail_threaded)
    finally:
        rows = [(relative, relative, outcomes.get(number, Outcome("not run"))) for number, relative in enumerate(inputs)]
        _write_index(out / INDEX_NAME, rows)
    return BatchResult([(relative, outcome) for relative, _, outcome in rows], out / INDEX_NAME)


def add_parser(commands: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``batch`` command to ``gaitrs``'s subcommands."""
    batch = commands.add_parser("batch", help="track every video and frame folder in a tree, in parallel, resumably")
    batch.add_argument("input", type=Path, help="a folder: every video and folder of frames or silhouettes below it")
    batch.add_argument("-o", "--output", type=Path, required=True,
                       help="output folder: one folder per input at its relative path, and index.csv")
    batch.add_argument("--workers", type=int, default=None,
                       help=f"worker processes on this machine (default: one per core, here {_pool.cores()})")
    batch.add_argument("--scheduler", default=None, metavar="ADDRESS",
                       help="run on the Dask cluster whose scheduler is at ADDRESS (e.g. tcp://host:8786) instead")
    batch.add_argument("--resize", type=int, default=DEFAULT_RESIZE, metavar="WIDTH",
                       help=f"as for gaitrs track (default {DEFAULT_RESIZE})")
    batch.add_argument("--smooth", type=float, default=CUTOFF_HZ, metavar="HZ",
                       help=f"as for gaitrs track (default {CUTOFF_HZ:g})")
    batch.add_argument("--no-overlay", dest="overlay", action="store_false", help="write no overlay videos")
    batch.add_argument("--no-plot", dest="plot", action="store_false", help="draw no angles.png")
    batch.add_argument("--threaded", action=argparse.BooleanOptionalAction, default=None,
                       help="run each input's decoding, tracking and writing side by side in threads (default: on a "
                            "cluster, with fewer workers than cores, and for the last inputs, which a worker outlasts; "
                            "as many workers as cores keep them busy alone)")
    batch.add_argument("--quiet", action="store_true", help="no progress bar")
    return batch


def run(arguments: argparse.Namespace) -> list[str]:
    """Run ``gaitrs batch``; the warnings for the command's exit status (failures were printed
    as they happened)."""
    if arguments.workers is not None and arguments.workers < 1:
        raise InvalidInputError(f"--workers must be at least 1; got {arguments.workers}")
    options = TrackOptions(resize=arguments.resize, smooth=arguments.smooth, overlay=arguments.overlay,
                           plot=arguments.plot)
    result = run_batch(arguments.input, arguments.output, options, arguments.workers, arguments.scheduler,
                       progress=not arguments.quiet, threaded=arguments.threaded)
    done, skipped, failed = (result.count(status) for status in ("done", "skipped", "failed"))
    say(f"{len(result.outcomes)} inputs in {arguments.input}: {done} tracked, {skipped} done before, "
        f"{failed} failed; index {result.index}")
    warned = sum(1 for _, outcome in result.outcomes if outcome.status != "failed" and outcome.message)
    return [f"{count} {what}; see {result.index}" for count, what in
            [(failed, "failed"), (warned, "tracked with a warning")] if count]
