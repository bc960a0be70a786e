"""The automatic binarization threshold on the extraction function ``f`` (method.md §3).

Otsu's method fails here: the walker covers a few per cent of the frame and the background's
``f`` has a long tail (sensor noise, compression), so the best split of the histogram falls
inside the walker's own values (on our synthetic walk Otsu puts it at √f = 0.24, missing the
darker clothing, where the clean split lies at √f ≈ 0.05). We use the noise instead. Most
pixels of most frames show the background, so a frame's 80th percentile of ``f`` (the largest
of its channels) measures the noise's spread, robustly while the walker covers under a fifth
of the frame (beyond, the threshold only grows, missing low-contrast parts first). Small
changes enter ``f`` squared (``f ≈ Δ²/8 · (1/(b+1)² + 1/(256−b)²)``), so a change
:data:`NOISE_MULTIPLE` times that spread is reached at ``T = NOISE_MULTIPLE² · q80(f)``. With
3, measured before any cleaning: on a synthetic walk written as mp4 (compression makes the noise
heavy tailed) 0.2 % false positives more than 2 px from the walker and 0.05 % of the walker
missed; with raw Gaussian noise of σ = 3 grey levels 0.01 % and 0.13 %; on the real indoor
video 3.9 % of the frame flagged, the walker, her shadows and little else. (The median in place
of the 80th percentile reads the mp4's noise as four times smaller than the raw noise's, so no
one multiple suited both.)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from gaitrs._numbers import real
from gaitrs.errors import InvalidInputError
from gaitrs.extraction import extraction, extraction_image

__all__ = ["MAX_NOISE_MULTIPLE", "MIN_THRESHOLD", "NOISE_MULTIPLE", "automatic_threshold", "noise_level"]

NOISE_MULTIPLE = 3.0
"""How many typical noise deviations a change must exceed to count (see the module doc)."""

MAX_NOISE_MULTIPLE = 1000.0
"""The largest multiple accepted: far past it ``T`` exceeds every value ``f`` takes (``f < 1``)."""

MIN_THRESHOLD = float(extraction(131, 128))
"""The threshold never goes below a change of 3 grey levels at mid-grey, so a noiseless video
(synthetic, or a codec that smooths the noise away) still has one."""

NOISE_QUANTILE = 0.8
"""The quantile of a frame's ``f`` taken for its noise (see the module doc)."""

_NOISE_FRAMES = 9
"""Frames :func:`noise_level` looks at (evenly spread over those given)."""


def noise_level(images: Sequence[np.ndarray], background: np.ndarray) -> float:
    """The median over frames of each frame's :data:`NOISE_QUANTILE` of ``f`` against
    ``background`` (uint8 grey levels, as ``images``)."""
    if len(images) == 0:
        raise InvalidInputError("the noise level needs at least one frame")
    step = max(1, len(images) // _NOISE_FRAMES)
    return float(np.median([np.quantile(extraction_image(image, background), NOISE_QUANTILE) for image in images[::step]]))


def automatic_threshold(images: Sequence[np.ndarray], background: np.ndarray, multiple: float = NOISE_MULTIPLE) -> float:
    """``T = max(MIN_THRESHOLD, multiple² · noise_level(images, background))``."""
    multiple = real(multiple)
    if not (0 < multiple <= MAX_NOISE_MULTIPLE):
        raise InvalidInputError(f"the noise multiple must lie in (0, {MAX_NOISE_MULTIPLE:g}]; got {multiple}")
    return max(MIN_THRESHOLD, multiple**2 * noise_level(images, background))
