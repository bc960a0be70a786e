"""Real walking motion, frame by frame, to drive walkers drawn without the tracker's model.

A :class:`Motion` is a walk as ten contract angles (``shared/method.md`` §7) and the trunk's lean
at every frame. Angles are sagittal segment angles in the lab frame, in degrees: ``φ`` of a
segment (proximal → distal) is its angle from straight down, + when the distal end is forward
(the walking direction); ``hip = φ(thigh)``, ``knee = φ(thigh) − φ(shank)`` (flexion +),
``ankle = φ(foot) − φ(shank) − 90`` with the foot axis heel → toe (dorsiflexion +),
``shoulder = φ(upper arm)``, ``elbow = φ(forearm) − φ(upper arm)`` (flexion +). ``trunk`` is the
hip-centres → shoulders line's lean from straight up, + forward. Because they are lab-frame
angles, the same numbers describe the image of a side-view walker.

Two kinds are offered:

* :func:`load` — whole real trials (:func:`available` lists them), derived by
  ``tools/derive_walks.py`` from motion-capture recordings and shipped in
  ``gaitrs/data/walks.json``; each names its files, their terms and its derivation. Real
  step-to-step variation is kept.
* :func:`varied_cycle` — a mean gait cycle of :mod:`gaitrs.gait_cycles` walked for a while with
  seeded stride-to-stride variation (stride time, per-joint offset and amplitude), smooth across
  strides.

>>> from gaitrs.foreign import motion
>>> walk = motion.load("cmu_35_01").resampled(25.0)
>>> walk.angles.shape[1], walk.fps
(10, 25.0)
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from importlib import resources

import numpy as np

from gaitrs import gait_cycles

__all__ = ["JOINT_NAMES", "Motion", "available", "load", "varied_cycle"]

JOINT_NAMES: tuple[str, ...] = gait_cycles.JOINT_NAMES
"""Columns of :attr:`Motion.angles`, contract order."""

CUTOFF_OF_NYQUIST = 0.8
"""Band limit when resampling to a lower rate, as a fraction of the new Nyquist frequency."""
KERNEL_PERIODS = 3.0
"""Half-length of the windowed-sinc low-pass, in periods of its cut-off."""

DEFAULT_STRIDE_S = 1.1
"""Stride time (s) of a cycle whose source gives no cadence (~109 steps/min, adults' normal)."""
STRIDE_TIME_CV = 0.025
"""Stride-to-stride coefficient of variation of stride time (healthy adults: ~2-3 %)."""
OFFSET_SD_DEG = 1.5
"""SD (deg) of a joint's per-stride offset."""
GAIN_SD = 0.05
"""SD of a joint's per-stride amplitude gain about 1 (5 % of a 60° knee swing = 1.5°)."""
TRUNK_OFFSET_SD_DEG = 0.5
"""SD (deg) of the trunk lean's per-stride offset."""
PHASE_STEPS_PER_STRIDE = 256


@dataclass(frozen=True, eq=False)
class Motion:
    """A walk, frame by frame.

    Attributes:
        name: short identifier (a trial of :func:`available`, or ``<cycle>_varied``).
        source: what was recorded, the files and their terms.
        fps: frames per second.
        angles: (n, 10) degrees, columns :data:`JOINT_NAMES` (contract order).
        trunk: (n,) trunk lean from vertical, degrees, forward +.
        derivation: how the numbers were made from the source, step by step.
    """

    name: str
    source: str
    fps: float
    angles: np.ndarray
    trunk: np.ndarray
    derivation: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        """Check shapes and rate; store read-only float copies."""
        angles = np.array(self.angles, dtype=float)
        trunk = np.array(self.trunk, dtype=float)
        if angles.ndim != 2 or angles.shape[1] != len(JOINT_NAMES):
            raise ValueError(f"angles must have shape (n, 10), got {angles.shape}")
        if trunk.shape != (len(angles),):
            raise ValueError(f"trunk must have shape ({len(angles)},), got {trunk.shape}")
        if not (np.isfinite(self.fps) and self.fps > 0):
            raise ValueError(f"fps must be positive, got {self.fps}")
        for arr in (angles, trunk):
            arr.flags.writeable = False
        object.__setattr__(self, "angles", angles)
        object.__setattr__(self, "trunk", trunk)
        object.__setattr__(self, "fps", float(self.fps))

    def seconds(self) -> float:
        """Duration in seconds: frames / fps."""
        return len(self.trunk) / self.fps

    def resampled(self, fps: float) -> Motion:
        """The same walk at ``fps`` frames per second, over the same span of time.

        Going down in rate, the angles are first low-passed at 0.8 × the new Nyquist frequency
        (a Blackman-windowed sinc, zero phase, ends extended by odd reflection) so that nothing
        aliases; then every rate is interpolated by Catmull-Rom cubics, so angles stay continuous
        and smooth. New frame k is at time k / fps."""
        if not (np.isfinite(fps) and fps > 0):
            raise ValueError(f"fps must be positive, got {fps}")
        values = np.column_stack([self.angles, self.trunk])
        if fps < self.fps:
            values = _lowpass(values, CUTOFF_OF_NYQUIST * 0.5 * fps / self.fps)
        span = (len(values) - 1) / self.fps
        count = int(np.floor(span * fps + 1e-9)) + 1
        new = _catmull_rom(values, np.arange(count) * self.fps / fps)
        step = f"Resampled {self.fps:g} -> {fps:g} Hz " + (
            "(windowed-sinc low-pass at 0.8 x the new Nyquist, then Catmull-Rom cubics)."
            if fps < self.fps else "(Catmull-Rom cubics).")
        return Motion(self.name, self.source, fps, new[:, :-1], new[:, -1],
                      self.derivation + (step,))

    def __repr__(self) -> str:
        return f"Motion({self.name!r}, {len(self.trunk)} frames at {self.fps:g} Hz)"


def _lowpass(x: np.ndarray, cutoff: float) -> np.ndarray:
    """Columns of x low-passed at ``cutoff`` cycles per sample (< 0.5), zero phase, unit DC gain."""
    half = int(np.ceil(KERNEL_PERIODS / cutoff))
    k = np.arange(-half, half + 1)
    kernel = 2.0 * cutoff * np.sinc(2.0 * cutoff * k) * np.blackman(len(k))
    kernel /= kernel.sum()
    pad = min(half, len(x) - 1)
    ext = np.concatenate([2.0 * x[0] - x[pad:0:-1], x, 2.0 * x[-1] - x[-2:-pad - 2:-1]])
    ext = np.concatenate([np.repeat(ext[:1], half - pad, 0), ext,
                          np.repeat(ext[-1:], half - pad, 0)])
    return np.column_stack([np.convolve(col, kernel, mode="valid") for col in ext.T])


def _catmull_rom(y: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Rows of y (samples at 0, 1, …) interpolated at fractional indices u by Catmull-Rom cubics;
    the ends are extended linearly, so the curve passes through every sample."""
    if len(y) == 1:
        return np.repeat(y, len(u), axis=0)
    ext = np.concatenate([2.0 * y[:1] - y[1:2], y, 2.0 * y[-1:] - y[-2:-1]])
    i = np.clip(np.floor(u).astype(int), 0, len(y) - 2)
    f = (u - i)[:, None]
    p0, p1, p2, p3 = ext[i], ext[i + 1], ext[i + 2], ext[i + 3]
    return 0.5 * (2.0 * p1 + (p2 - p0) * f + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * f ** 2
                  + (3.0 * (p1 - p2) + p3 - p0) * f ** 3)


# --------------------------------------------------------------------------------------------
# Shipped trials
# --------------------------------------------------------------------------------------------

@cache
def _walks() -> dict:
    """The shipped walks.json."""
    return json.loads(resources.files("gaitrs.data").joinpath("walks.json").read_text("utf-8"))


def available() -> list[str]:
    """Names of the real recorded trials shipped, in the order they were derived."""
    return [t["name"] for t in _walks()["trials"]]


def load(name: str) -> Motion:
    """The shipped real trial called ``name`` (one of :func:`available`), whole, at its own rate.

    Raises:
        ValueError: ``name`` is not shipped; the message lists those that are.
    """
    entry = next((t for t in _walks()["trials"] if t["name"] == name), None)
    if entry is None:
        raise ValueError(f"unknown walk {name!r}; available: {available()}")
    files = "; ".join(f"{f['path']} ({f['terms']})" for f in entry["files"])
    return Motion(name, f"{entry['description']}. Files: {files}", entry["fps"],
                  np.column_stack([entry["angles"][j] for j in JOINT_NAMES]), entry["trunk"],
                  tuple(entry["derivation"]))


# --------------------------------------------------------------------------------------------
# Mean cycles with stride-to-stride variation
# --------------------------------------------------------------------------------------------

def varied_cycle(cycle: str, seconds: float, fps: float, rng: np.random.Generator) -> Motion:
    """The :mod:`gaitrs.gait_cycles` mean cycle ``cycle`` walked for ``seconds`` at ``fps``, with
    stride-to-stride variation drawn from ``rng``.

    Each stride gets its own duration (the source's stride time, or 1.1 s where it gives no
    cadence, with a CV of 2.5 %), and per joint an offset (SD 1.5°) and an amplitude gain about
    the joint's mean (SD 5 %); the trunk gets an offset (SD 0.5°). These values sit at the
    strides' middles and are blended between them by raised cosines, so the phase and every
    angle are continuous and smooth. The walk starts at a random phase. The trunk follows the
    mean trunk-lean cycle shipped with the real trials (walks.json ``trunk_cycle``).

    Raises:
        ValueError: unknown ``cycle`` (as :func:`gaitrs.gait_cycles.load`), or ``seconds`` or
            ``fps`` not positive.
    """
    source = gait_cycles.load(cycle)
    if not (seconds > 0 and fps > 0 and np.isfinite(seconds) and np.isfinite(fps)):
        raise ValueError(f"seconds and fps must be positive, got {seconds}, {fps}")
    stride_s = 120.0 / source.cadence if source.cadence else DEFAULT_STRIDE_S
    strides = int(np.ceil(seconds / (stride_s * (1.0 - 4.0 * STRIDE_TIME_CV)))) + 3
    knots = _stride_knots(rng, strides, stride_s)
    start = rng.uniform(0.0, 1.0)
    phase = _phase_at(np.arange(int(round(seconds * fps))) / fps, knots["duration"], start)
    blend = _blend(knots, phase)
    mean = source.angles(np.arange(200) / 200.0).mean(axis=0)
    angles = mean + blend["gain"] * (source.angles(phase) - mean) + blend["offset"]
    trunk = _trunk_cycle(phase) + blend["trunk"][:, 0]
    return Motion(f"{cycle}_varied", _varied_source(source), fps, angles, trunk,
                  _varied_derivation(cycle, stride_s, start))


def _stride_knots(rng: np.random.Generator, strides: int, stride_s: float) -> dict:
    """Per-stride duration (s), joint offsets (deg), gains and trunk offset, drawn from rng."""
    z = np.clip(rng.standard_normal(strides), -3.0, 3.0)
    return {"duration": stride_s * (1.0 + STRIDE_TIME_CV * z),
            "offset": OFFSET_SD_DEG * rng.standard_normal((strides, len(JOINT_NAMES))),
            "gain": 1.0 + GAIN_SD * rng.standard_normal((strides, len(JOINT_NAMES))),
            "trunk": TRUNK_OFFSET_SD_DEG * rng.standard_normal((strides, 1))}


def _raised_cosine(values: np.ndarray, phase: np.ndarray) -> np.ndarray:
    """Per-stride values (strides, m), stride k's value at phase k + 0.5, blended smoothly
    (raised cosine, zero slope at each knot) at ``phase`` (cycles from the walk's first stride)."""
    u = np.clip(np.asarray(phase) - 0.5, 0.0, len(values) - 1.0)
    i = np.minimum(np.floor(u).astype(int), len(values) - 2)
    w = (0.5 - 0.5 * np.cos(np.pi * (u - i)))[..., None]
    return (1.0 - w) * values[i] + w * values[i + 1]


def _phase_at(times: np.ndarray, durations: np.ndarray, start: float) -> np.ndarray:
    """Phase (cycles; 0 = right initial contact) at ``times`` when stride k lasts durations[k]
    around its middle and the rate 1/duration is blended smoothly between strides."""
    p = np.linspace(0.0, len(durations), len(durations) * PHASE_STEPS_PER_STRIDE + 1)
    dt = _raised_cosine(durations[:, None], p)[:, 0]
    elapsed = np.concatenate([[0.0], np.cumsum(0.5 * (dt[1:] + dt[:-1]) * np.diff(p))])
    return np.interp(times + np.interp(start, p, elapsed), elapsed, p)


def _blend(knots: dict, phase: np.ndarray) -> dict[str, np.ndarray]:
    """Offsets, gains and trunk offset at each frame's phase."""
    return {k: _raised_cosine(v, phase) for k, v in knots.items() if k != "duration"}


def _trunk_cycle(phase: np.ndarray) -> np.ndarray:
    """The shipped mean trunk-lean cycle (deg) at ``phase``."""
    c = _walks()["trunk_cycle"]
    k = np.arange(1, len(c["a"]) + 1)
    arg = 2.0 * np.pi * np.asarray(phase)[:, None] * k
    return c["a0"] + np.cos(arg) @ np.array(c["a"]) + np.sin(arg) @ np.array(c["b"])


def _varied_source(source: gait_cycles.GaitCycle) -> str:
    """The ``source`` text of a varied cycle."""
    trunk = _walks()["trunk_cycle"]
    return (f"Mean gait cycle '{source.name}' ({source.source}), walked with synthetic "
            f"stride-to-stride variation; trunk lean: {trunk['derivation']}")


def _varied_derivation(cycle: str, stride_s: float, start: float) -> tuple[str, ...]:
    """The ``derivation`` steps of a varied cycle."""
    return (f"Angles of gaitrs.gait_cycles.load({cycle!r}) at a phase starting at {start:.3f}.",
            f"Stride time {stride_s:.3f} s with CV {STRIDE_TIME_CV:.1%} per stride; per stride "
            f"and joint an offset (SD {OFFSET_SD_DEG} deg) and an amplitude gain about the "
            f"joint's mean (SD {GAIN_SD:.0%}); trunk offset SD {TRUNK_OFFSET_SD_DEG} deg.",
            "Per-stride values sit at the strides' middles and are blended by raised cosines; "
            "the phase rate (1/stride time) likewise, so phase and angles are smooth.")
