"""gaitrs: joint-angle curves and gait identity from side-view video of a person walking.

The body model, its projection, the pose evaluation function and every per-pixel computation
are Rust (``gaitrs._native``);
this package adds frame input (:func:`open_frames`), the silhouette and edges
(:class:`Segmenter`), the tracker (:class:`Tracker`), the whole pipeline from a video to its
files (:func:`track_video`, :mod:`gaitrs.pipeline`), the curves' low-pass (:func:`smooth_tracked`,
:mod:`gaitrs.smoothing`), synthetic walkers (:mod:`gaitrs.synth`), real
gait cycles (:mod:`gaitrs.gait_cycles`), the six key poses the tracker starts from
(:mod:`gaitrs.key_poses`), ``pose.csv`` (:mod:`gaitrs.posecsv`), gait recognition from the
tracked angle curves (:func:`sequence_gait`, :func:`recognize`, :func:`recognize_arrays`,
:mod:`gaitrs.recognition`) and the ``gaitrs`` command (:mod:`gaitrs.cli`).

>>> import gaitrs
>>> model = gaitrs.BodyModel(stature=200)
>>> mask, labels = gaitrs.render(model, gaitrs.Pose(x=192, y=150, knee_r=40), gaitrs.Camera(384, 288))
>>> mask.shape, int(labels.max()) <= len(gaitrs.PART_NAMES)
((288, 384), True)
"""

from gaitrs._native import (
    JOINT_NAMES,
    PART_NAMES,
    BodyModel,
    Camera,
    Evaluation,
    Observation,
    PartScore,
    PefConfig,
    Pose,
    TrackConfig,
    __version__,
    evaluate,
    fit_width,
    landmarks,
    place_on_floor,
    render,
)
from gaitrs.edges import edge_map
from gaitrs.errors import GaitrsError, InternalError, InvalidInputError, OutputError
from gaitrs.frames import FrameSource, Truncation, open_frames
from gaitrs.pipeline import TrackOptions, TrackResult, track_video
from gaitrs.recognition import GaitParameters, Scores, SequenceGait, recognize, recognize_arrays, sequence_gait
from gaitrs.silhouette import SegmentConfig, Segmenter
from gaitrs.smoothing import smooth_tracked
from gaitrs.tracking import TrackedFrame, Tracker, fit_build

__all__ = [
    "JOINT_NAMES",
    "PART_NAMES",
    "BodyModel",
    "Camera",
    "Evaluation",
    "FrameSource",
    "GaitParameters",
    "GaitrsError",
    "InternalError",
    "InvalidInputError",
    "Observation",
    "OutputError",
    "PartScore",
    "PefConfig",
    "Pose",
    "Scores",
    "SegmentConfig",
    "Segmenter",
    "SequenceGait",
    "TrackConfig",
    "TrackOptions",
    "TrackResult",
    "TrackedFrame",
    "Tracker",
    "Truncation",
    "__version__",
    "edge_map",
    "evaluate",
    "fit_build",
    "fit_width",
    "landmarks",
    "open_frames",
    "place_on_floor",
    "recognize",
    "recognize_arrays",
    "render",
    "sequence_gait",
    "smooth_tracked",
    "track_video",
]
