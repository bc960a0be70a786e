"""Frames where the tracker slipped, found and bridged before cycles are cut.

The tracker now and then loses a leg for a few frames (typically the far and near legs swapped
where they cross), which puts 20–60° spikes in the hip and knee curves. Walking is periodic, so
within a pass each joint's curve is fitted by a Fourier series of :data:`HARMONICS` harmonics at
the pass's period, by least squares over the frames not yet rejected, :data:`ROUNDS` times; a
frame is rejected when any joint lies further from its fit than :data:`SLIP_DEG` or
:data:`SLIP_MADS` robust standard deviations (1.4826 × the median absolute residual), whichever is
larger. The rejected frames are then replaced by the fit over the kept ones (a straight line
between the kept neighbours would cut a peak short), so the curve stays the tracker's own
wherever it can be trusted.
"""

from __future__ import annotations

import numpy as np

__all__ = ["HARMONICS", "ROUNDS", "SLIP_DEG", "SLIP_MADS", "bridge", "periodic_fit", "slipped_frames"]

HARMONICS = 4
"""Harmonics of the periodic fit: enough for the knee's double bump, too few to follow a spike."""

ROUNDS = 3
"""Fits, each without the frames the previous one rejected."""

SLIP_DEG = 10.0
"""Residuals below this many degrees are never a slip (tracking error is a few degrees)."""

SLIP_MADS = 4.0
"""Residuals above this many robust standard deviations are a slip."""


def _design(times: np.ndarray, period_s: float) -> np.ndarray:
    arg = 2 * np.pi * times[:, None] / period_s * np.arange(1, HARMONICS + 1)
    return np.hstack([np.ones((times.size, 1)), np.cos(arg), np.sin(arg)])


def periodic_fit(times: np.ndarray, curves: np.ndarray, period_s: float, kept: np.ndarray) -> np.ndarray | None:
    """Each joint's least-squares Fourier series over the ``kept`` frames, evaluated at every
    frame; ``None`` when too few frames are kept to fit it."""
    design = _design(np.asarray(times, float), period_s)
    if kept.sum() <= design.shape[1]:
        return None
    return design @ np.linalg.lstsq(design[kept], curves[kept], rcond=None)[0]


def slipped_frames(times: np.ndarray, curves: np.ndarray, period_s: float) -> np.ndarray:
    """A boolean per frame of ``curves`` (frames × joints, degrees): ``True`` where it slipped."""
    curves = np.asarray(curves, float)
    slipped = np.zeros(curves.shape[0], bool)
    for _ in range(ROUNDS):
        fit = periodic_fit(times, curves, period_s, ~slipped)
        if fit is None:
            break
        residual = np.abs(curves - fit)
        spread = 1.4826 * np.median(residual[~slipped], axis=0)
        slipped = np.any(residual > np.maximum(SLIP_DEG, SLIP_MADS * spread), axis=1)
    return slipped


def bridge(times: np.ndarray, curves: np.ndarray, slipped: np.ndarray, period_s: float) -> np.ndarray:
    """``curves`` with the ``slipped`` frames replaced by the periodic fit over the kept ones."""
    curves = np.asarray(curves, float)
    slipped = np.asarray(slipped, bool)
    fit = periodic_fit(times, curves, period_s, ~slipped) if slipped.any() else None
    return curves.copy() if fit is None else np.where(slipped[:, None], fit, curves)
