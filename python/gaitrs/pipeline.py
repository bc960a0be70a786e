"""``gaitrs track``: from a video, a folder of frames or of silhouettes to joint-angle curves.

:func:`track_video` runs the whole job, streaming the frames (memory stays bounded):

1. open the input (:func:`gaitrs.frames.open_frames`);
2. *background*: one pass samples frames for the LMedS background and the threshold, and the
   sampled frames' silhouettes measure the person's stature (:mod:`gaitrs.observe`): too small
   to fit is an error, and a frame's silhouette under half that tall is no person (``too small``);
3. per frame, *decode* and *segmentation* (downscale, silhouette, edges) run in a thread ahead
   of *tracking* (:meth:`gaitrs.Tracker.track`, which sizes the body model to that stature and
   fits its build to the first frames) and *writing* (the overlay frame, drawn and encoded in a thread behind);
4. the files, all in the output folder, written as the records come (:mod:`gaitrs.outputs`:
   none is kept per frame):

   ``pose.csv``
       method.md §7's contract: one row per frame decoded in the range, ``frame`` the input's
       frame index; pose fields empty where no person is seen, ``status`` saying why
       (:data:`gaitrs.results.EMPTY_STATUSES`). Positions are in the input's pixels whatever
       the processing size. The pose fields are low-pass filtered over each run of frames
       (:mod:`gaitrs.smoothing`, 6 Hz unless :attr:`TrackOptions.smooth` says otherwise, 0: as
       fitted); ``pef`` is the S of the pose as fitted, which the overlay draws.
   ``summary.json``
       the input, frames, fps, size, the body model fitted, the smoothing, each walking pass
       (:mod:`gaitrs.passes`: frames, motion, facing, statuses, angle ranges), frames per
       status, warnings, the truncation if any, and seconds per stage (:data:`STAGES`):
       ``seconds`` on the clock (decode and segmentation run beside tracking and writing, so
       the stages may add up to more than ``total``) and ``cpu_seconds``, the CPU time of the
       thread running each (:mod:`gaitrs._timing`; ``total`` the whole process's).
   ``overlay.mp4`` (``overlay.avi`` where mp4 cannot be written)
       every frame at the processing size with the model drawn over it (:mod:`gaitrs.overlay`);
       not with :attr:`TrackOptions.overlay` false.
   ``angles.png``
       the joint-angle curves (:mod:`gaitrs.plots`); not with :attr:`TrackOptions.plot` false.
   ``pose.mot``
       the angles for OpenSim (:mod:`gaitrs.mot`).

Everything is written into a staging folder beside the output folder and moved into it only
when the job has succeeded (:mod:`gaitrs._staging`), so an error or Ctrl-C leaves no file
half-written and the output folder as it was.

Errors (:class:`gaitrs.InvalidInputError`): no such input, not a video, no frame in the range,
a person under :data:`MIN_STATURE` pixels tall; :class:`gaitrs.OutputError`: an output folder
that cannot be written (found before the work), no room for the files (after it). Warnings, with
every file still written (:attr:`TrackResult.warnings`): a truncated video (the frames that
decode are tracked; a folder's frames up to one of another size or that does not read), no
person in any frame.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import time
from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from tqdm import tqdm

from gaitrs import identity
from gaitrs._native import BodyModel, Camera, Observation, PefConfig, Pose, TrackConfig, __version__
from gaitrs._numbers import real
from gaitrs._staging import staged_folder
from gaitrs._threads import Sink, opencv_in_one_thread, prefetch
from gaitrs._timing import StageTimes
from gaitrs.errors import InvalidInputError
from gaitrs.frames import FrameSource, open_frames
from gaitrs.observe import DEFAULT_RESIZE, Observer, estimate_stature
from gaitrs.overlay import OverlayWriter
from gaitrs.outputs import RecordOutputs
from gaitrs.passes import WalkingPass, motion_range
from gaitrs.plots import preload as preload_plotting
from gaitrs.results import FrameRecord
from gaitrs.smoothing import CUTOFF_HZ, ORDER, check_cutoff
from gaitrs.tracking import Tracker

__all__ = ["AHEAD", "AHEAD_BYTES", "MIN_STATURE", "NO_VIEW", "STAGES", "WINDOW_FPS", "TrackOptions", "TrackResult",
           "config_for", "frames_ahead", "track_video"]

STAGES = ("decode", "background", "segmentation", "tracking", "writing")
"""The stages ``summary.json`` times, in seconds."""

WINDOW_FPS = 25.0
"""The frame rate ``TrackConfig.change_window``'s unit is measured at (``frame_change``, the most a
joint turns in a frame at 25 frames/s)."""


def config_for(fps: float) -> TrackConfig:
    """Our tracker's constants for a video at ``fps``: below :data:`WINDOW_FPS` a joint turns
    further between frames, and the tracked frames' window is widened by ``WINDOW_FPS / fps``
    (above it the window is left as measured, looser than needed). Measured with
    benchmarks/track_accuracy.py's 24 walkers rendered at 12.5 frames/s: near and far hip 1.86 /
    2.25° with the window as at 25 frames/s, 0.97 / 1.19° widened (0.96 / 1.31° without a
    window), knee 3.04 / 3.66°, 1.96 / 2.31° (1.93 / 2.45°)."""
    default = TrackConfig()
    if not (math.isfinite(fps) and 0 < fps < WINDOW_FPS):
        return default
    return TrackConfig(change_window=default.change_window * WINDOW_FPS / fps)


MIN_STATURE = 40.0
"""The shortest person, in processing pixels, the tracker is asked to fit: below it a limb is
a few pixels wide and the body model's parts cannot be told apart."""

NO_VIEW = 0.5
"""A silhouette covering more than this fraction of the frame is no person (``no view``): a
whole walker, even one as tall as the frame, covers under a sixth of a 4:3 frame; a black
frame, a covered camera or a change of the light the segmenter cannot match covers it all."""


@dataclass(frozen=True)
class TrackOptions:
    """How to run :func:`track_video`.

    Attributes:
        start, end: track frames ``start ≤ index < end`` (``end=None``: to the last).
        kind: the input's kind, ``auto``, ``video``, ``frames`` or ``silhouettes``.
        fps: frames per second, ``None`` for the input's own.
        stature: the person's stature in input pixels, used with the generic build; ``None``
            fits stature and build to the first frames (:meth:`gaitrs.Tracker.track`).
        resize: frames wider than this are downscaled to it; ``None`` or 0 keeps the size.
        progress: show progress bars on stderr.
        threaded: run decoding and segmentation, tracking, and writing side by side in threads
            (and the entry's backward tracking beside the forward one), OpenCV's own pool of
            threads off meanwhile (``cv2.setNumThreads(1)``, its count put back after:
            :func:`gaitrs._threads.opencv_in_one_thread`); ``False`` runs them in turn in the
            caller's thread, for a process sharing the cores with others (``gaitrs batch``'s
            workers). The outputs are the same.
        config: the tracker's constants (:class:`gaitrs.TrackConfig`), ``None`` for ours, with the
            tracked frames' window widened for a video under :data:`WINDOW_FPS` frames/s
            (:func:`config_for`).
        smooth: the cut-off, Hz, of the low-pass the written poses are filtered with
            (:mod:`gaitrs.smoothing`), at least 0.5; 0 writes them as fitted. A cut-off too near
            half the frame rate filters nothing (``summary.json`` says ``"smoothing": null``).
        overlay, plot: write ``overlay.mp4`` and ``angles.png`` (a whole gait database may want
            only the tables: on the benchmark video the overlay costs 0.9 ms of CPU a frame,
            0.55 of it encoding, and the plot 0.15 s a video).
    """

    start: int = 0
    end: int | None = None
    kind: str = "auto"
    fps: float | None = None
    stature: float | None = None
    resize: int | None = DEFAULT_RESIZE
    progress: bool = False
    threaded: bool = True
    config: TrackConfig | None = None
    smooth: float = CUTOFF_HZ
    overlay: bool = True
    plot: bool = True

    def __post_init__(self) -> None:
        check_cutoff(real(self.smooth))
        if self.stature is not None and not (math.isfinite(real(self.stature)) and self.stature > 0):
            raise InvalidInputError(f"the stature must be a positive number of pixels; got {self.stature}")
        if self.resize is not None and self.resize < 0:
            raise InvalidInputError(f"resize must be a width in pixels, or 0 to keep the size; got {self.resize}")


@dataclass(frozen=True)
class TrackResult:
    """What :func:`track_video` did: the output folder, the files by role (``pose``,
    ``summary``, ``overlay``, ``angles``, ``mot``), the walking passes, the warnings (one line
    each) and the summary as written. Each frame's result is in ``pose.csv``
    (:func:`gaitrs.posecsv.read_pose_csv`): none is kept in memory while tracking."""

    out_dir: Path
    files: dict[str, Path]
    passes: list[WalkingPass]
    warnings: list[str]
    summary: dict


def _check_stature(stature: float, scale: float) -> None:
    """Raise when ``stature`` (processing pixels) is under :data:`MIN_STATURE`."""
    if stature >= MIN_STATURE:
        return
    where = f" after downscaling by {scale:.2f} (--resize 0 keeps the full size)" if scale < 1 else ""
    raise InvalidInputError(
        f"the person is only {stature:.0f} px tall{where}; tracking needs at least {MIN_STATURE:.0f} px"
    )


def _stature(options: TrackOptions, observer: Observer, samples: list[np.ndarray]) -> float | None:
    """The stature in processing pixels, for the frames' gate and the size check: the user's,
    else measured on the samples, else ``None``."""
    stature = options.stature * observer.scale if options.stature is not None else estimate_stature(samples)
    if stature is not None:
        _check_stature(stature, observer.scale)
    return stature


def _empty_status(mask: np.ndarray, box: tuple[int, int, int, int], stature: float | None) -> str | None:
    """Why the frame whose silhouette is ``mask``, of bounding box ``box``, has no person (``no
    person``, ``too small``, ``no view``), ``None`` if it may have one."""
    x, y, w, h = box
    if w == 0:
        return "no person"
    if w * h > NO_VIEW * mask.size and cv2.countNonZero(mask[y : y + h, x : x + w]) > NO_VIEW * mask.size:
        return "no view"
    if stature is not None and h < stature / 2:
        return "too small"
    return None


def _touches_border(box: tuple[int, int, int, int], shape: tuple[int, ...]) -> bool:
    """Whether a silhouette with this bounding box reaches the border of an image of ``shape``
    (the person partly out of view)."""
    x, y, w, h = box
    return w > 0 and (x == 0 or y == 0 or x + w == shape[1] or y + h == shape[0])


def _in_input_pixels(pose: Pose | None, scale: float) -> Pose | None:
    return pose if pose is None or scale == 1.0 else pose.replace(x=pose.x / scale, y=pose.y / scale)


AHEAD = 32
"""Frames observed ahead of the tracker, at most (each its image and observation: 10.6 MiB more
at the peak than with 4 ahead, at 384 × 288), unless their images pass :data:`AHEAD_BYTES`. The
tracker takes 2 ms for most frames and tens where it initializes the pose again, and decoding
and segmentation share the other core with the overlay: with 4 frames ahead, one thread or the
other often waited for the other with a core idle. On the pipeline benchmark's video, median of
14 runs alternating: 1.47 s with 4 ahead, 1.42 with 16, 1.35 with 32, 1.33 with 64."""

AHEAD_BYTES = 24 << 20
"""The most the images of the frames observed ahead may take, bytes, beyond 4 frames' (32 frames
of 640 × 360, 9 of 1280 × 720, 4 of 4K kept whole with ``--resize 0``)."""

AT_LIMIT_WARNING = (0.1, 5)
"""The share of a pass's frames, and the fewest frames, with a joint at an end of its range of
motion (:func:`gaitrs.passes.at_limit`) from which ``gaitrs track`` warns of it (two frames of a
damaged 18-frame video are no news)."""

MIN_LAG = 8
"""The fewest frames behind the last tracked at which their limbs' labelling is decided
(:mod:`gaitrs.identity`), however large the images held meanwhile."""


def frames_ahead(size: tuple[int, int]) -> int:
    """How many frames of the processing ``size`` (width, height) are observed ahead of the
    tracker: :data:`AHEAD`, fewer where their BGR images would pass :data:`AHEAD_BYTES`, at
    least 4."""
    width, height = size
    return max(4, min(AHEAD, AHEAD_BYTES // (3 * width * height)))


class _Gate:
    """The observed frames as the tracker gets them, each made an :class:`gaitrs.Observation`
    in the thread that observes it (half a millisecond a frame off the tracker's thread): a
    frame whose silhouette cannot be a whole person (:func:`_empty_status`) goes in empty.
    Remembers each frame (its index, time and image; not its mask and edges, which the
    observation holds as the tracker needs them) until its result comes back
    (:meth:`Tracker.track` reads a few frames ahead), and the seconds spent waiting for frames,
    which are not the tracker's (``waiting``, a stage of its own)."""

    def __init__(self, observer: Observer, stature: float | None, pef: PefConfig | None, threaded: bool) -> None:
        self.observer, self.stature, self.pef, self.threaded = observer, stature, pef, threaded
        self.pending: deque[tuple[tuple[int, float, np.ndarray], str | None, bool]] = deque()
        self.waiting = StageTimes(("frames",))

    def _judged(self) -> Iterator[tuple[tuple[int, float, np.ndarray], str | None, bool, Observation]]:
        """Each frame observed (its index, time and image), why it is empty (or ``None``),
        whether it is partly out of view, and its observation: in the thread that observes it."""
        empty = np.zeros(self.observer.size[::-1], np.uint8)
        nothing = Observation(empty, empty, self.pef)
        for seen in self.observer:
            with self.observer.times.timing("segmentation"):
                box = cv2.boundingRect(seen.mask)
                status = _empty_status(seen.mask, box, self.stature)
                observation = Observation(seen.mask, seen.edges, self.pef) if status is None else nothing
            yield (seen.index, seen.time_s, seen.image), status, _touches_border(box, seen.mask.shape), observation

    def __iter__(self) -> Iterator[Observation]:
        frames = iter(prefetch(self._judged(), frames_ahead(self.observer.size), threaded=self.threaded))
        with contextlib.closing(frames):
            while True:
                with self.waiting.timing("frames"):
                    judged = next(frames, None)
                if judged is None:
                    return
                self.pending.append(judged[:3])
                yield judged[3]


def _track(observer: Observer, stature: float | None, model: BodyModel | None, overlay: OverlayWriter | None,
           outputs: RecordOutputs, options: TrackOptions, times: StageTimes) -> BodyModel | None:
    """Track every frame with ``model`` (``None``: the build fitted by :meth:`Tracker.track` to
    the first frames, to ``stature`` measured on the frames sampled over the whole input, or
    failing it to theirs), drawing each into ``overlay`` (if any) and giving its record to ``outputs``
    in a thread behind; the model used."""
    config = options.config if options.config is not None else config_for(observer.source.fps)
    tracker = Tracker(model, None, config, stature)  # its camera level over the walker's floor
    default_camera = Camera(*observer.size)
    gate = _Gate(observer, stature, config.pef, options.threaded)
    if options.threaded and options.plot:
        preload_plotting()

    def write(frame: tuple) -> None:
        image, record, pose, body = frame  # the tracker's model when the frame was tracked
        with times.timing("writing"):
            if overlay is not None:
                overlay.write(image, record, pose, body, tracker.camera or default_camera)
            outputs.add(record, None if body is None else body.stature / observer.scale)

    bar = tqdm(total=observer.source.expected, desc="tracking", unit="frame", leave=False, disable=not options.progress)
    # The frames' images wait for the labelling of their limbs (gaitrs.identity) too: as many
    # as the images ahead may be.
    lag = max(MIN_LAG, min(identity.LAG, frames_ahead(observer.size)))
    results = tracker.track(gate, options.threaded, lag=lag, fps=observer.source.fps)
    alone = opencv_in_one_thread() if options.threaded else contextlib.nullcontext()
    with alone, bar, Sink(write, threaded=options.threaded) as writing, contextlib.closing(results):
        while True:
            waited = gate.waiting.wall["frames"], gate.waiting.cpu["frames"]
            with times.timing("tracking"):
                result = next(results, None)
            times.add("tracking", waited[0] - gate.waiting.wall["frames"], waited[1] - gate.waiting.cpu["frames"])
            if result is None:
                break
            if stature is None and tracker.model is not None:
                stature = tracker.model.stature
                _check_stature(stature, observer.scale)
            (index, time_s, image), status, partial = gate.pending.popleft()
            pose = result.pose
            record = FrameRecord(index, time_s, _in_input_pixels(pose, observer.scale), result.score,
                                 status or result.status, result.direction, partial)
            writing.put((image, record, pose, tracker.model))
            bar.update()
    if outputs.frames == 0:
        raise InvalidInputError(f"{observer.source.path}: no frame decodes from frame {observer.source.start} on")
    return tracker.model


def _warnings(source: FrameSource, outputs: RecordOutputs) -> list[str]:
    """One line per thing the user should know although every file was written."""
    warnings = [str(source.truncation)] if source.truncation is not None else []
    if not outputs.posed:
        warnings.append(f"no person was seen in any of the {outputs.frames} frames; pose.csv has only empty rows")
    for number, walk in enumerate(outputs.passes, 1):
        for name, count in walk.at_limit.items():
            if count >= max(AT_LIMIT_WARNING[0] * walk.posed, AT_LIMIT_WARNING[1]):
                low, high = motion_range(name)
                warnings.append(f"pass {number} (frames {walk.first}-{walk.last}): {name} at an end of its range of "
                                f"motion ({low:+g} or {high:+g} deg) in {count} of {walk.posed} frames; there the fit "
                                "wanted more than a person's joint can do, and the angle is the range's end, not a "
                                "measurement")
    return warnings


def _summary(source: FrameSource, observer: Observer, options: TrackOptions, model: BodyModel | None,
             outputs: RecordOutputs, warnings: list[str], files: dict[str, Path], seconds: dict[str, float],
             cpu_seconds: dict[str, float]) -> dict:
    """``summary.json``'s content."""
    truncation = source.truncation
    return {
        "gaitrs": __version__,
        "input": str(source.path),
        "kind": source.kind,
        "frames": outputs.frames,
        "frame_range": [outputs.first, outputs.last],
        "fps": source.fps,
        "size": list(source.size),
        "processing": {"size": list(observer.size), "scale": round(observer.scale, 6)},
        "body_model": None if model is None else {
            "stature": round(model.stature / observer.scale, 2),
            "width": model.width,
            "from": "--stature" if options.stature is not None else "stature measured on frames sampled over the input, build fitted to the first frames",
        },
        "smoothing": None if outputs.cutoff is None else {
            "filter": f"Butterworth low-pass, order {ORDER}, run forward and backward (zero lag)",
            "cutoff_hz": outputs.cutoff,
        },
        "statuses": dict(outputs.statuses),
        "passes": [walk.to_json() for walk in outputs.passes],
        "truncated": None if truncation is None else {"stopped_at": truncation.stopped_at, "expected": truncation.expected},
        "warnings": warnings,
        "seconds": {name: round(value, 4) for name, value in seconds.items()},
        "cpu_seconds": {name: round(value, 4) for name, value in cpu_seconds.items()},
        "files": {role: path.name for role, path in files.items()},
    }


def track_video(path: str | os.PathLike[str], out_dir: str | os.PathLike[str],
                options: TrackOptions = TrackOptions()) -> TrackResult:
    """Track the person in ``path`` and write every output into ``out_dir`` (see the module
    doc). Raises :class:`gaitrs.InvalidInputError` for input that cannot be tracked and
    :class:`gaitrs.OutputError` for outputs that cannot be written."""
    began, cpu = time.perf_counter(), time.process_time()
    times = StageTimes(STAGES)
    source = open_frames(path, options.kind, options.start, options.end, options.fps)
    out = Path(out_dir)
    with staged_folder(out, last=("summary.json",)) as stage:
        with times.timing("background", process=True):  # its LMedS runs in a pool of threads
            observer, samples = Observer.prepare(source, options.resize, times, options.progress)
        stature = _stature(options, observer, samples)
        overlay = OverlayWriter(stage, observer.size, source.fps) if options.overlay else None
        files = {"pose": stage / "pose.csv", "summary": stage / "summary.json", "mot": stage / "pose.mot"}
        if overlay is not None:
            files["overlay"] = overlay.path
        if options.plot:
            files["angles"] = stage / "angles.png"
        with RecordOutputs(files, source.path.stem, source.fps, f"{source.path.name}: joint angles",
                           options.smooth) as outputs:
            try:
                given = BodyModel(stature) if options.stature is not None else None
                model = _track(observer, stature, given, overlay, outputs, options, times)
            finally:
                if overlay is not None:
                    with times.timing("writing"):
                        overlay.close()
            with times.timing("writing"):
                if overlay is not None:
                    overlay.verify()
                outputs.finish()
        warnings = _warnings(source, outputs)
        seconds = times.wall | {"total": time.perf_counter() - began}
        cpu_seconds = times.cpu | {"total": time.process_time() - cpu}
        summary = _summary(source, observer, options, model, outputs, warnings, files, seconds, cpu_seconds)
        files["summary"].write_text(json.dumps(summary, indent=2, ensure_ascii=False) + "\n")
    return TrackResult(out, {role: out / p.name for role, p in files.items()}, outputs.passes, warnings, summary)
