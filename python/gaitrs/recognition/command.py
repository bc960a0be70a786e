"""``gaitrs recognize TRACK_DIR [TRACK_DIR …] --labels LABELS.csv -o OUTDIR``.

Reads the track folders (:mod:`.tracks`), finds each sequence's gait cycles and features
(:mod:`.api`), evaluates leave-one-out identification and verification for dynamic, static
and fused features, and writes ``OUTDIR/report.json``, ``OUTDIR/cmc.png`` and ``OUTDIR/roc.png``.
A sequence with no whole gait cycle is left out and listed under ``"excluded"``; static and fused
features are evaluated only where every sequence's summary gives its body model. The files are
written into a staging folder and moved into ``OUTDIR`` only when all are done, ``report.json``
last (:mod:`gaitrs._staging`), so an error or Ctrl-C leaves ``OUTDIR`` as it was.

:func:`add_parser` adds the command to ``gaitrs``'s sub-commands and :func:`execute` runs it as
``gaitrs``'s other commands run (:mod:`gaitrs.cli`: it returns its warnings, and raises
:class:`gaitrs.GaitrsError` on bad input, which ``gaitrs`` turns into one line and status 2).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from pathlib import Path

from gaitrs._say import say
from gaitrs._staging import staged_folder
from gaitrs.errors import InvalidInputError
from gaitrs.posecsv import read_pose_csv
from gaitrs.recognition import plots
from gaitrs.recognition.distances import DEFAULT_MAX_SHIFT
from gaitrs.recognition.fusion import FUSIONS
from gaitrs.recognition.evaluation import Scores
from gaitrs.recognition.api import DISTANCES, NORMALIZATIONS, SequenceGait, recognize, sequence_gait
from gaitrs.recognition.tracks import POSE_FILE, find_track_dirs, read_body_model, read_labels, read_pass_frames

__all__ = ["CMC_FILE", "REPORT_FILE", "ROC_FILE", "add_parser", "execute"]

REPORT_FILE, CMC_FILE, ROC_FILE = "report.json", "cmc.png", "roc.png"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``recognize`` to ``subparsers`` (those of the ``gaitrs`` parser)."""
    summary = "identify and verify walkers from their tracked gait"
    parser = subparsers.add_parser("recognize", help=summary, description=f"{summary.capitalize()}: leave-one-out "
                                   "CMC, ROC and EER of dynamic, static and fused features.")
    parser.add_argument("tracks", nargs="+", type=Path, metavar="TRACK_DIR",
                        help="an output folder of gaitrs track, or a folder holding them")
    parser.add_argument("--labels", type=Path, required=True, help="CSV with the header sequence,subject")
    parser.add_argument("-o", "--output", type=Path, required=True, help="output folder")
    parser.add_argument("--distance", choices=DISTANCES, default="euclidean",
                        help="dynamic distance: the paper's euclidean, or shift (tolerates timing differences)")
    parser.add_argument("--max-shift", type=int, default=DEFAULT_MAX_SHIFT,
                        help=f"circular shifts tried each way by --distance shift, samples (default {DEFAULT_MAX_SHIFT})")
    parser.add_argument("--normalize", choices=NORMALIZATIONS, default="cohort",
                        help="cohort: each distance measured against the two sequences' distances to the others "
                        "(default); none: the distances as they are, as in the paper")
    parser.add_argument("--fusion", choices=FUSIONS, default="reliability",
                        help="reliability: a pair's dynamic distance weighs less where a sequence lies far from all "
                        "others, its tracking lost (default); sum: the plain sum rule")
    parser.add_argument("--scale", type=float, default=None, metavar="M_PER_PX",
                        help="metres per pixel at the walking plane, for stride lengths in metres")
    return parser


def _gait(track_dir: Path, scale: float | None) -> SequenceGait:
    try:
        rows = read_pose_csv(track_dir / POSE_FILE)
    except (ValueError, KeyError) as error:
        raise InvalidInputError(f"{track_dir / POSE_FILE}: cannot read it ({error})") from None
    return sequence_gait(track_dir.name, rows, read_body_model(track_dir), scale, passes=read_pass_frames(track_dir))


def _sequence_entry(gait: SequenceGait, subject: str) -> dict:
    return {"sequence": gait.name, "subject": subject, "cycles": int(gait.cycles.shape[0]),
            "stature": gait.stature, "width": gait.width,
            "passes": [dataclasses.asdict(parameters) for parameters in gait.passes]}


def _report(arguments: argparse.Namespace) -> tuple[dict, dict[str, Scores]]:
    """The report's content, and the scores to plot."""
    labels = read_labels(arguments.labels)
    gaits = [_gait(track_dir, arguments.scale) for track_dir in find_track_dirs(arguments.tracks)]
    unlabelled = [gait.name for gait in gaits if gait.name not in labels]
    if unlabelled:
        raise InvalidInputError(f"{arguments.labels}: no label for sequence {unlabelled[0]!r}")
    used = [gait for gait in gaits if gait.cycles.shape[0] > 0]
    if len(used) < 2:
        raise InvalidInputError(f"fewer than two sequences hold a whole gait cycle ({len(used)} of {len(gaits)})")
    subjects = [labels[gait.name] for gait in used]
    scores = recognize(used, subjects, distance=arguments.distance, max_shift=arguments.max_shift,
                       normalize=arguments.normalize, fusion=arguments.fusion)
    report = {"distance": arguments.distance, "normalize": arguments.normalize, "fusion": arguments.fusion,
              **{name: score.to_json() for name, score in scores.items()},
              "static_known": "static" in scores,
              "excluded": [{"sequence": g.name, "reason": "no whole gait cycle"} for g in gaits if g.cycles.shape[0] == 0],
              "sequences": [_sequence_entry(gait, labels[gait.name]) for gait in gaits]}
    return report, scores


def _write(output: Path, report: dict, scores: dict[str, Scores]) -> None:
    """Write the plots and report.json into ``output``, all of them or none."""
    with staged_folder(output, last=(REPORT_FILE,)) as stage:
        plots.plot_cmc(scores, stage / CMC_FILE)
        plots.plot_roc(scores, stage / ROC_FILE)
        report["plots"] = [CMC_FILE, ROC_FILE]
        (stage / REPORT_FILE).write_text(json.dumps(report, indent=2) + "\n", "utf-8")


def execute(arguments: argparse.Namespace) -> list[str]:
    """Run ``gaitrs recognize``, print its figures and return its warnings (one line each)."""
    report, scores = _report(arguments)
    _write(arguments.output, report, scores)
    for name in ("dynamic", "static", "fused"):
        if name in report:
            figures = report[name]
            say(f"{name:8} rank-1 {figures['rank1']:6.1%}  EER {figures['eer']:6.1%}  ({figures['probes']} probes)")
    say(f"wrote {arguments.output / REPORT_FILE}, {CMC_FILE}, {ROC_FILE}")
    warnings = [f"{entry['sequence']}: {entry['reason']}; left out" for entry in report["excluded"]]
    if not report["static_known"]:
        warnings.append("not every sequence's summary.json gives its body model: dynamic features only")
    return warnings

