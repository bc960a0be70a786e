"""Cast shadows: a shadow darkens the background without changing its chromaticity.

A pixel that differs from the background is taken for shadow when every channel is darkened by
a ratio within ``[ratio_min, ratio_max]`` of the background's and its chromaticity (each
channel's share of the sum) moves by at most ``chroma`` (after Horprasert et al. 1999 and
Cucchiara et al. 2003). Dark clothing on a grey floor passes the chromaticity test too, which
is why the lower ratio bound matters and why :class:`gaitrs.silhouette.Segmenter` applies the
test only near the walker's feet.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["ShadowTest"]


@dataclass(frozen=True)
class ShadowTest:
    """The shadow test's bounds: brightness ratio (current over background, per channel) and
    the largest change of chromaticity."""

    ratio_min: float = 0.5
    ratio_max: float = 0.92
    chroma: float = 0.03

    def __post_init__(self) -> None:
        if not (0 < self.ratio_min < self.ratio_max <= 1 and 0 <= self.chroma < 1):
            raise InvalidInputError(f"a shadow test needs 0 < ratio_min < ratio_max <= 1 and 0 <= chroma < 1; got {self}")

    def __call__(self, image: np.ndarray, background: np.ndarray) -> np.ndarray:
        """Which pixels look like shadow on the background: bool ``H × W`` (uint8 BGR
        ``H × W × 3`` image and background levels, or crops of them)."""
        if image.ndim != 3 or image.shape != background.shape:
            raise InvalidInputError(f"the shadow test needs colour images of one shape; got {image.shape} and {background.shape}")
        a, b = image.astype(np.float32) + 1.0, background.astype(np.float32) + 1.0
        ratio = a / b
        darker = np.all((ratio >= self.ratio_min) & (ratio <= self.ratio_max), axis=2)
        shift = np.abs(a / a.sum(axis=2, keepdims=True) - b / b.sum(axis=2, keepdims=True)).max(axis=2)
        return darker & (shift <= self.chroma)
