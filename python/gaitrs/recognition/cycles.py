"""Gait cycles found in the joint-angle curves themselves, and the gait parameters of a pass.

The event that starts each cycle is the upward zero crossing of the hip difference
``d(t) = hip_r(t) − hip_l(t)`` about its mean: the right thigh swinging forward past the left.
It comes once per cycle (stride), is found to a fraction of a frame by linear interpolation, and
needs no foot contact to be seen. On the eight shipped real cycles (:mod:`gaitrs.gait_cycles`) it
falls 69–74 % of the cycle after right initial contact (heel strike), in right mid-swing: a cycle
here runs from right mid-swing to right mid-swing, and every cycle of every walker starts at the
same event, which is what phase alignment asks.

The period is first estimated from the autocorrelations of the thigh and knee curves (or of ``d``
alone); a crossing counts only once ``d``
has swung well below and then well above its mean (hysteresis), crossings closer than half a
period are dropped, and so are cycles whose duration is far from the median (the walker
stopping). Each cycle is resampled to a fixed number of samples over [0, 1) of its phase.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = [
    "CYCLE_SAMPLES",
    "GaitParameters",
    "PERIOD_RANGE_S",
    "cycle_events",
    "gait_parameters",
    "period",
    "resample_cycles",
]

CYCLE_SAMPLES = 64
"""Samples per resampled cycle: 2.3 per frame of a 1.1 s cycle at 25 frames/s."""

PERIOD_RANGE_S = (0.6, 2.5)
"""Gait cycle durations looked for, seconds: cadence 48 to 200 steps/min."""

PEAK_SHARE = 0.7
"""An autocorrelation peak this close to the highest counts as the period (:func:`period`)."""

BAND_SHARE = 0.5
"""The crossings' hysteresis band as a share of the hip difference's standard deviation (for a
sine, 35 % of its amplitude)."""

DURATION_TOLERANCE = 0.3
"""A cycle is kept when its duration is within this fraction of the pass's median cycle."""


def _check_curve(times: np.ndarray, values: np.ndarray) -> None:
    if times.ndim != 1 or values.shape[0] != times.shape[0]:
        raise InvalidInputError(f"times ({times.shape}) and curves ({values.shape}) must have one row per frame")
    if not (np.all(np.isfinite(times)) and np.all(np.isfinite(values))):
        raise InvalidInputError("times and curves must be finite (no NaN): pass only tracked frames")
    if times.size > 1 and np.any(np.diff(times) <= 0):
        raise InvalidInputError("times must increase strictly")


def _autocorrelation(centred: np.ndarray) -> np.ndarray:
    """Mean lagged product of a centred signal at lags 0 … n − 1."""
    n = centred.size
    return np.correlate(centred, centred, mode="full")[n - 1 :] / np.maximum(n - np.arange(n), 1)


def period(times: np.ndarray, signal: np.ndarray) -> float | None:
    """The period (s) of ``signal`` sampled at uniform ``times``: the shortest lag within
    :data:`PERIOD_RANGE_S` whose autocorrelation peak reaches :data:`PEAK_SHARE` of the highest
    (multiples of the period peak nearly as high), refined by a parabola through it and its
    neighbours; ``None`` when the signal is shorter than twice the shortest period or has no
    peak.

    ``signal`` may be several curves (frames × curves) of one walk: their autocorrelations, each
    divided by its value at lag 0, are summed, so a joint the tracker confused for a while (whose
    own peak moves) is outvoted by the others (:func:`.passes.pass_period` says which curves).
    Lags go up to half the signal, so that each is averaged over at least as many frames as it
    spans (up to all but two frames, a pass of 3.2 s had its period found at twice the truth): a
    pass shorter than two periods has none.
    """
    times, signal = np.asarray(times, float), np.asarray(signal, float)
    _check_curve(times, signal)
    if times.size < 4:
        return None
    step = float(np.median(np.diff(times)))
    curves = signal.reshape(signal.shape[0], -1)
    full = np.zeros(times.size)
    for curve in curves.T:
        own = _autocorrelation(curve - curve.mean())
        if own[0] > 0:
            full += own / own[0]
    n = times.size
    low, high = int(np.ceil(PERIOD_RANGE_S[0] / step)), min(int(PERIOD_RANGE_S[1] / step), n // 2)
    peaks = [k for k in range(max(low, 1), high + 1) if full[k] >= full[k - 1] and full[k] >= full[k + 1]]
    highest = max((full[k] for k in peaks), default=0.0)
    if highest <= 0:
        return None
    k = next(k for k in peaks if full[k] >= PEAK_SHARE * highest)
    left, mid, right = full[k - 1], full[k], full[k + 1]
    curvature = left - 2 * mid + right
    offset = 0.5 * (left - right) / curvature if curvature < 0 else 0.0
    return (k + offset) * step


def _upward_crossings(times: np.ndarray, signal: np.ndarray, band: float) -> list[float]:
    """Times where ``signal`` passes zero going up, linearly interpolated between frames, each
    counted only when the signal has been below −``band`` since the last one and rises above
    +``band`` before falling below 0 again (a Schmitt trigger: noise near 0 makes no crossing)."""
    crossings: list[float] = []
    armed, candidate = False, None
    for i in range(1, signal.size):
        if signal[i] < -band:
            armed, candidate = True, None
        elif armed and signal[i - 1] < 0 <= signal[i]:
            fraction = -signal[i - 1] / (signal[i] - signal[i - 1])
            candidate = float(times[i - 1] + fraction * (times[i] - times[i - 1]))
        if candidate is not None and signal[i] > band:
            crossings.append(candidate)
            armed, candidate = False, None
    return crossings


def cycle_events(
    times: np.ndarray, hip_l: np.ndarray, hip_r: np.ndarray, period_s: float | None = None
) -> np.ndarray:
    """Start times (s) of the gait cycles in one pass, consecutive pairs bounding one cycle.

    ``times`` are the tracked frames' times (uniform steps, increasing); ``hip_l``, ``hip_r`` the
    thigh angles (deg) there; ``period_s`` the pass's period where known (else :func:`period`
    of the hip difference). The hysteresis band of the crossings is :data:`BAND_SHARE` of the
    hip difference's standard deviation. Fewer than two events (no whole cycle) gives what was
    found.
    """
    times, hip_l, hip_r = (np.asarray(a, float) for a in (times, hip_l, hip_r))
    if hip_l.shape != hip_r.shape:
        raise InvalidInputError(f"hip_l ({hip_l.shape}) and hip_r ({hip_r.shape}) must have one value per frame each")
    _check_curve(times, hip_r - hip_l)
    difference = hip_r - hip_l
    estimate = period(times, difference) if period_s is None else period_s
    if estimate is None:
        return np.empty(0)
    centred = difference - difference.mean()
    events: list[float] = []
    for event in _upward_crossings(times, centred, BAND_SHARE * centred.std()):
        if not events or event - events[-1] >= 0.5 * estimate:
            events.append(event)
    return np.asarray(events)


def _kept_cycles(events: np.ndarray) -> list[tuple[float, float]]:
    """Consecutive event pairs whose duration is near the median duration."""
    pairs = list(zip(events[:-1], events[1:]))
    if not pairs:
        return []
    median = float(np.median([end - start for start, end in pairs]))
    return [(s, e) for s, e in pairs if abs((e - s) - median) <= DURATION_TOLERANCE * median]


def resample_cycles(
    times: np.ndarray, curves: np.ndarray, events: np.ndarray, samples: int = CYCLE_SAMPLES
) -> np.ndarray:
    """Each kept cycle of ``curves`` (frames × joints) resampled at ``samples`` phases in
    [0, 1): an array cycles × samples × joints, linearly interpolated in time."""
    times, curves = np.asarray(times, float), np.asarray(curves, float)
    if curves.ndim == 1:
        curves = curves[:, None]
    _check_curve(times, curves)
    if samples < 2:
        raise InvalidInputError(f"a cycle needs at least 2 samples, got {samples}")
    phase = np.arange(samples) / samples
    cycles = []
    for start, end in _kept_cycles(np.asarray(events, float)):
        at = start + phase * (end - start)
        cycles.append(np.stack([np.interp(at, times, curves[:, j]) for j in range(curves.shape[1])], axis=1))
    return np.asarray(cycles).reshape(len(cycles), samples, curves.shape[1])


@dataclass(frozen=True)
class GaitParameters:
    """What gait analysis reports of one pass.

    Attributes:
        cycles: whole cycles found and kept.
        cycle_s: mean cycle (stride) duration, seconds.
        cadence: steps per minute, two steps per cycle: ``120 / cycle_s``.
        stride_px: mean pelvis travel along x per cycle, pixels.
        stride_m: the same in metres, where a scale was given; else ``None``.
    """

    cycles: int
    cycle_s: float
    cadence: float
    stride_px: float
    stride_m: float | None


def gait_parameters(
    times: np.ndarray, x: np.ndarray, events: np.ndarray, scale_m_per_px: float | None = None
) -> GaitParameters | None:
    """Cadence, cycle duration and stride length over the kept cycles bounded by ``events``;
    ``x`` is the pelvis image x per frame. ``None`` when there is no whole cycle."""
    times, x = np.asarray(times, float), np.asarray(x, float)
    _check_curve(times, x)
    if scale_m_per_px is not None and not (np.isfinite(scale_m_per_px) and scale_m_per_px > 0):
        raise InvalidInputError(f"the scale must be a positive number of metres per pixel, got {scale_m_per_px}")
    kept = _kept_cycles(np.asarray(events, float))
    if not kept:
        return None
    cycle_s = float(np.mean([end - start for start, end in kept]))
    stride_px = float(np.mean([abs(np.interp(end, times, x) - np.interp(start, times, x)) for start, end in kept]))
    stride_m = stride_px * scale_m_per_px if scale_m_per_px is not None else None
    return GaitParameters(len(kept), cycle_s, 120.0 / cycle_s, stride_px, stride_m)
