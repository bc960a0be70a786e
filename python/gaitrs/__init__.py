"""gaitrs: joint-angle curves and gait identity from side-view video of a person walking.

The body model, its projection, the pose evaluation function and every per-pixel computation
are Rust (``gaitrs._native``);
this package adds synthetic walkers (:mod:`gaitrs.synth`), real gait cycles
(:mod:`gaitrs.gait_cycles`), the six key poses the tracker starts from (:mod:`gaitrs.key_poses`),
``pose.csv`` (:mod:`gaitrs.posecsv`) and the ``gaitrs`` command (:mod:`gaitrs.cli`).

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
from gaitrs.errors import GaitrsError, InvalidInputError
from gaitrs.tracking import TrackedFrame, Tracker, fit_build

__all__ = [
    "JOINT_NAMES",
    "PART_NAMES",
    "BodyModel",
    "Camera",
    "Evaluation",
    "GaitrsError",
    "InvalidInputError",
    "Observation",
    "PartScore",
    "PefConfig",
    "Pose",
    "TrackConfig",
    "TrackedFrame",
    "Tracker",
    "__version__",
    "evaluate",
    "fit_build",
    "fit_width",
    "landmarks",
    "place_on_floor",
    "render",
]
