"""Cast shadows: a shadow darkens the background without changing its chromaticity.

A pixel that differs from the background is taken for shadow when every channel is darkened by
a ratio within ``[ratio_min, ratio_max]`` of the background's and its chromaticity (each
channel's share of the sum) moves by at most ``chroma`` (after Horprasert et al. 1999 and
Cucchiara et al. 2003). Dark clothing on a grey floor passes the chromaticity test too, which
is why the lower ratio bound matters and why :class:`gaitrs.silhouette.Segmenter` applies the
test only near the walker's feet. **Decision:** ``ratio_min`` = 0.65: the real indoor video's
floor shadow darkens by 0.70–0.87; dark shoes on a grey floor darken it by 0.4–0.6 where the
floor's texture varies (the synthetic walker's do), and a bound of 0.5 took the toes of a foot
on the floor for shadow (near-ankle error 8.3° against 4.0° with 0.65, measured with
``benchmarks/track_accuracy.py --segment`` on 12 sequences).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["ShadowTest"]


@dataclass(frozen=True)
class ShadowTest:
    """The shadow test's bounds: brightness ratio (current over background, per channel) and
    the largest change of chromaticity."""

    ratio_min: float = 0.65
    ratio_max: float = 0.92
    chroma: float = 0.03

    def __post_init__(self) -> None:
        if not (0 < self.ratio_min < self.ratio_max <= 1 and 0 <= self.chroma < 1):
            raise InvalidInputError(f"a shadow test needs 0 < ratio_min < ratio_max <= 1 and 0 <= chroma < 1; got {self}")

    def ratio_bounds(self, background: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per pixel and channel, the levels ``a`` darkened within the ratio bounds,
        ``low ≤ a ≤ high`` (uint8, the background's shape): ``cv2.inRange`` on them is the
        ratio test. The ratio is of levels plus one, so black stays defined."""
        b = background.astype(np.float64) + 1.0
        low = np.clip(np.ceil(self.ratio_min * b - 1.0 - 1e-9), 0, 255)
        high = np.clip(np.floor(self.ratio_max * b - 1.0 + 1e-9), -1, 255)
        empty = high < low  # no level qualifies: an interval nothing falls in
        return np.where(empty, 255, low).astype(np.uint8), np.where(empty, 0, high).astype(np.uint8)

    def same_chromaticity(self, image: np.ndarray, background: np.ndarray) -> np.ndarray:
        """Whether each pixel's chromaticity (each channel's share of the sum, of levels plus
        one) is within ``chroma`` of the background's: ``N × 3`` uint8 pixels, bool ``N``."""
        a, b = image.astype(np.float32) + 1.0, background.astype(np.float32) + 1.0
        a /= (a[:, 0] + a[:, 1] + a[:, 2])[:, None]  # sums of whole numbers: exact in any order
        b /= (b[:, 0] + b[:, 1] + b[:, 2])[:, None]
        shift = np.abs(a - b, out=a)
        return np.maximum(np.maximum(shift[:, 0], shift[:, 1]), shift[:, 2]) <= self.chroma

    def __call__(self, image: np.ndarray, background: np.ndarray) -> np.ndarray:
        """Which pixels look like shadow on the background: bool ``H × W`` (uint8 BGR
        ``H × W × 3`` image and background levels, or crops of them)."""
        if image.ndim != 3 or image.shape != background.shape:
            raise InvalidInputError(f"the shadow test needs colour images of one shape; got {image.shape} and {background.shape}")
        low, high = self.ratio_bounds(background)
        darker = cv2.inRange(image, low, high) > 0
        darker[darker] = self.same_chromaticity(image[darker], background[darker])
        return darker
