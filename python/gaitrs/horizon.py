"""The camera's horizon: where the perspective of depth converges, at the walker's hip height.

A side-view camera sees the far limbs a little smaller than the near ones and each drawn toward
the point that depth converges to. For a level camera that point lies on the horizon, the row
of the camera's own height, and a :class:`gaitrs.Camera` made for the frames' size alone puts
it at the image's centre, wherever the walker stands: one walking in the lower half of the image
is then seen as from above her head, and her far foot is drawn too high above the near one (the
model's foot turned to reach the silhouette's). Gait recordings place the camera level and
square to the walker's path, at about her hip or knee height; :func:`level_camera` puts the
horizon :data:`HORIZON_HEIGHT` of her stature above the floor under her feet. A camera given
(:class:`gaitrs.Tracker`'s ``camera``) is taken as it is.

Measured on ``benchmarks/foreign_accuracy.py``'s 24 walks (true masks; their cameras stand
0.43–0.64 statures high), against the horizon at the image's centre: near / far ankle 6.7 /
6.8° against 9.4 / 8.6°, knee 5.6 / 5.6° against 6.1 / 6.2° and hip 3.4 / 3.4° against 3.8 /
3.5° with each frame's legs put the right way round; as written the legs of one walk came out
the wrong way round throughout (4.3 % of the frames against 1.0 %), which the joints' spacing
from the stature then put right (``gaitrs_body::BodyModel::new``). With each walk's own camera
(its focal length and horizon; a diagnostic run), ankles 5.9 / 6.3°.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from gaitrs._native import Camera, Observation

__all__ = ["HORIZON_HEIGHT", "floor_row", "level_camera"]

HORIZON_HEIGHT = 0.53
"""The camera's height above the floor, in statures of the walker: her hip joint's height
(Drillis–Contini's 0.530, as :mod:`gaitrs_body`'s proportions take it)."""


def floor_row(frames: Iterable[np.ndarray | Observation]) -> float | None:
    """The image row of the floor under the walker: the median of the silhouettes' lowest rows
    over ``frames`` (masks, or :class:`gaitrs.Observation` s), counting only those that touch
    neither the image's top nor its bottom; ``None`` without one."""
    rows = []
    for frame in frames:
        if isinstance(frame, Observation):
            span, height = frame.foreground_rows, frame.height
        else:
            filled = np.flatnonzero(np.asarray(frame).any(axis=1))
            span, height = ((int(filled[0]), int(filled[-1])) if filled.size else None), np.asarray(frame).shape[0]
        if span is not None and span[0] > 0 and span[1] < height - 1:
            rows.append(span[1])
    return float(np.median(rows)) if rows else None


def level_camera(width: int, height: int, floor: float, stature: float) -> Camera:
    """A camera for ``width`` × ``height`` frames (focal length the image diagonal, principal
    column the centre), level at :data:`HORIZON_HEIGHT` × ``stature`` pixels above the floor row
    ``floor``: its principal row there."""
    return Camera(width, height, None, None, floor - HORIZON_HEIGHT * stature)
