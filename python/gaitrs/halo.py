"""The silhouette's halo: boundary pixels that are more background than walker.

Optical blur, motion blur, compression and downscaling smear the walker's outline over a few
pixels, and a pixel there is a blend ``a = b + α (w − b)`` of the background ``b`` and the
walker's own colour ``w``. The extraction function flags a blend long before ``α`` reaches one
half (on the real indoor video, against a wall of level 215, a change of 8 levels is enough:
``α`` ≈ 0.05 for her black clothes), so the silhouette comes out a pixel or two wider all round
than the walker, and the body model fitted to it broader. :class:`HaloTrim` puts the boundary
where the blend is half walker: within ``band`` pixels of the silhouette's boundary, a pixel is
dropped when its colour lies less than ``alpha`` of the way from the background to the colour
of the nearest *core* pixel (at least ``core`` pixels inside, so past the smear), the walker's
colour there, and less than ``alpha`` of it the other way. A pixel changed further away from the
walker's colour is another material, no blend of the two: on the real indoor video her light
shoes (grey level ≈ 140 on a floor of ≈ 80) border her black trousers at a fraction of about −1,
and were trimmed away as halo, taking the toes out of the silhouette. Only a narrow band is
tested, as only it is a blend: wider regions that look like a blend (grey clothes on a white
wall are black blended with white) are left alone, and so is a boundary where the core's colour
is within ``min_contrast`` of the background's (nothing to measure ``α`` against). The test can
be repeated on what it leaves (``rounds``): where the smear is wider than ``core``, the first core
pixels are themselves blends, too light a measure of the walker's colour, and a blend pixel or so
stays. **Decision:** one round. A second took the synthetic test bar exactly to its edge, but on
the real indoor video (three processing widths) the legs were then put the wrong way round in 21
of 154 frames against 17 with one (a difference within the spread between the widths).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from gaitrs._native import halo_blends
from gaitrs.errors import InvalidInputError

__all__ = ["HaloTrim"]


@dataclass(frozen=True)
class HaloTrim:
    """The halo test's settings.

    Attributes:
        band: pixels at most this far inside the boundary are tested (the boundary pixel is 1).
        core: pixels at least this far inside give the walker's colour.
        reach: a tested pixel's nearest core pixel must be within this distance, pixels.
        alpha: the least blend fraction kept (and, negated, the most a pixel may have changed the
            other way and still be a blend).
        min_contrast: the least distance between the core's colour and the background's, grey
            levels (Euclidean over the channels), for the test to apply.
        rounds: the most times the test is applied, each on what the last left.
    """

    band: float = 2.0
    core: float = 3.0
    reach: float = 5.0
    alpha: float = 0.5
    min_contrast: float = 24.0
    rounds: int = 1

    def __post_init__(self) -> None:
        if not (0 < self.band < self.core and self.reach > 0 and 0 < self.alpha < 1 and self.min_contrast >= 0
                and self.rounds >= 1):
            raise InvalidInputError(f"a halo trim needs 0 < band < core, reach > 0, 0 < alpha < 1, rounds >= 1; got {self}")

    def __call__(self, mask: np.ndarray, image: np.ndarray, background: np.ndarray,
                 box: tuple[int, int, int, int] | None = None) -> np.ndarray:
        """``mask`` (uint8 ``H × W``, 255 on the walker) without its halo, for the BGR frame
        ``image`` and its ``background`` (uint8 ``H × W × 3``). ``box``, when given, is the
        mask's bounding box (``cv2.boundingRect``), found here otherwise."""
        for _ in range(self.rounds):
            trimmed = self._once(mask, image, background, box)
            if trimmed is mask:
                break
            mask, box = trimmed, None
        return mask

    def _once(self, mask: np.ndarray, image: np.ndarray, background: np.ndarray,
              box: tuple[int, int, int, int] | None) -> np.ndarray:
        """One round of the test: ``mask`` itself when it removes nothing. Only the mask's box,
        grown by a pixel, is looked at: OpenCV's distance transforms, then the test of each
        pixel in one pass in Rust (:func:`gaitrs._native.halo_blends`, numpy's arithmetic)."""
        x, y, w, h = cv2.boundingRect(mask) if box is None else box
        if w == 0:
            return mask
        x0, y0 = max(x - 1, 0), max(y - 1, 0)
        x1, y1 = min(x + w + 1, mask.shape[1]), min(y + h + 1, mask.shape[0])
        inside = cv2.distanceTransform(mask[y0:y1, x0:x1], cv2.DIST_L2, 5)  # (to the nearest 0)
        not_core = np.less(inside, self.core)
        if not_core.all():
            return mask
        to_core, labels = cv2.distanceTransformWithLabels(not_core.view(np.uint8), cv2.DIST_L2, 5,
                                                          labelType=cv2.DIST_LABEL_PIXEL)
        settings = (self.band, self.core, self.reach, self.alpha, self.min_contrast**2)
        rows, columns = halo_blends(inside, to_core, labels, image[y0:y1, x0:x1], background[y0:y1, x0:x1], settings)
        if rows.size == 0:
            return mask
        trimmed = mask.copy()
        trimmed[y0:y1, x0:x1][rows, columns] = 0
        return trimmed
