"""Weak changes joined to the walker: hysteresis on each pixel's own noise.

The threshold ``T`` on the extraction function is one number for the whole frame
(:mod:`gaitrs.threshold`), set by the noisiest pixels: a textured wall, its edges smeared by
compression, or one dark channel whose few levels of noise ``f`` magnifies. Clothes close to the
wall's colour (grey trousers on a grey wall, red on red brick) change their pixels by less than
``T`` but by many times those pixels' own noise, which the LMedS background measures as well as
its location (:func:`gaitrs.background.background_and_noise`). A pixel that differs from the
background by more than :attr:`WeakChanges.multiple` times its noise in some channel (and by
at least :attr:`WeakChanges.least_change` levels) is a *weak* change.

Weak changes join the walker's blob as whole regions, not pixel by pixel: a connected region of
them outside the blob, touching it, of at least :attr:`WeakChanges.least_area` of its area and
at most :attr:`WeakChanges.most_area` (a patch of light or shadow beside her, larger than she
is, is no part of her; a walker whose clothes match the wall may have been found only in part,
her legs without her torso, so the bound is twice her blob, not once).
Round a walker of high contrast the optical blur and the compression's ringing are weak changes
too, a rim one to three pixels wide broken into small pieces along the outline; joined pixel by
pixel they made every silhouette fatter (the masks' IoU median 0.898 → 0.858 on the foreign
walks), while the part of a walker the threshold missed is one region of the blob's own scale
(a leg, the trousers below a shirt). Measured in docs/segmentation.md.

>>> import numpy as np
>>> wall = np.full((40, 20, 3), 120, np.uint8)
>>> weak = WeakChanges().ranges(wall, np.full(wall.shape, 1.0, np.float32))
>>> int(weak[0][0, 0, 0]), int(weak[1][0, 0, 0])
(117, 123)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from gaitrs._numbers import real
from gaitrs.blobs import Blob
from gaitrs.errors import InvalidInputError

__all__ = ["WeakChanges"]


@dataclass(frozen=True)
class WeakChanges:
    """The weak changes' settings.

    Attributes:
        multiple: a weak change exceeds this many times its pixel-channel's noise, the LMedS
            scale (the largest of it and its eight neighbours': 41 samples estimate it to
            about a sixth).
        least_change: and this many grey levels.
        least_area, most_area: a region of weak changes joins the blob if its area is at least
            the first fraction of the blob's and at most the second.
        reach: regions are looked for within this fraction of the blob's height beside its box.

    **Decision** (docs/segmentation.md, the 24 foreign walks through ``gaitrs track``):
    ``multiple`` 3 and ``least_change`` 3 levels (the threshold's own least change,
    :data:`gaitrs.threshold.MIN_THRESHOLD`): legs 6.7 / 6.7° near / far against 7.3 / 7.1° with 4
    and 4 and 7.3 / 7.4° without; ``least_area`` 0.05 (0.02: the masks' IoU median 0.892 against
    0.896); ``most_area`` 2 (1 kept walk 21's torso out, found only by her legs: IoU 0.46
    against 0.66); ``reach`` 1, as :data:`gaitrs.blobs.PIECE_REACH` (legs as long as the torso
    and head above them).

    Raises :class:`gaitrs.InvalidInputError` for a setting out of its range (NaN included).
    """

    multiple: float = 3.0
    least_change: float = 3.0
    least_area: float = 0.05
    most_area: float = 2.0
    reach: float = 1.0

    def __post_init__(self) -> None:
        values = (self.multiple, self.least_change, self.least_area, self.most_area, self.reach)
        if not all(0 <= real(value) < math.inf for value in values) or not 0 < self.least_area <= self.most_area:
            raise InvalidInputError(f"weak changes need finite settings >= 0 and 0 < least_area <= most_area; got {self}")

    def ranges(self, background: np.ndarray, noise: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per pixel and channel, the levels no weak change reaches, ``low ≤ a ≤ high`` (uint8,
        the background's shape; ``cv2.inRange`` on them finds the unchanged): ``background``
        uint8 ``H × W × 3``, ``noise`` its LMedS scale, float ``H × W × 3``."""
        noise = np.asarray(noise)
        numeric = np.issubdtype(noise.dtype, np.integer) or np.issubdtype(noise.dtype, np.floating)
        if not (numeric and noise.shape == background.shape and np.all(np.isfinite(noise)) and np.all(noise >= 0)):
            raise InvalidInputError(
                f"the noise must be finite numbers >= 0 of the background's shape {background.shape}; got {noise.dtype} {noise.shape}")
        spread = cv2.dilate(np.asarray(noise, np.float32), np.ones((3, 3), np.uint8))
        reach = np.maximum(self.multiple * spread, self.least_change)
        level = background.astype(np.float32)
        low = np.clip(np.ceil(level - reach), 0, 255).astype(np.uint8)
        high = np.clip(np.floor(level + reach), 0, 255).astype(np.uint8)
        return low, high

    def join(self, blob: Blob, frame: np.ndarray, unchanged: tuple[np.ndarray, np.ndarray]) -> Blob:
        """``blob`` with the regions of weak changes in ``frame`` (uint8 BGR) that join it;
        ``unchanged`` is :meth:`ranges`. The blob itself when none does."""
        x, y, w, h = blob.box
        height, width = blob.mask.shape
        margin = int(round(self.reach * h))
        x0, y0, x1, y1 = max(x - margin, 0), max(y - margin, 0), min(x + w + margin, width), min(y + h + margin, height)
        rows, cols = slice(y0, y1), slice(x0, x1)
        strong = blob.mask[rows, cols]
        weak = cv2.bitwise_not(cv2.inRange(frame[rows, cols], unchanged[0][rows, cols], unchanged[1][rows, cols]))
        cv2.subtract(weak, strong, dst=weak)
        count, labels, stats, _ = cv2.connectedComponentsWithStats(weak, connectivity=8)
        if count < 2:
            return blob
        touching = np.zeros(count, bool)
        touching[labels[(cv2.dilate(strong, np.ones((3, 3), np.uint8)) > 0) & (weak > 0)]] = True
        area, areas = cv2.countNonZero(strong), stats[:, cv2.CC_STAT_AREA]
        joined = touching & (areas >= self.least_area * area) & (areas <= self.most_area * area)
        joined[0] = False
        if not joined.any():
            return blob
        mask = blob.mask.copy()
        region = mask[rows, cols]
        region[joined[labels]] = 255
        moments = cv2.moments(region, binaryImage=True)
        left, top, box_w, box_h = cv2.boundingRect(region)
        centroid = (x0 + moments["m10"] / moments["m00"], y0 + moments["m01"] / moments["m00"])
        return Blob(mask, (x0 + left, y0 + top, box_w, box_h), centroid)
