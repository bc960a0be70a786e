"""A synthetic gallery for recognition experiments: subjects, each with a body and a gait of
their own drawn from real motion, and several sequences of each.

A subject's gait is one of the real cycles of :mod:`gaitrs.gait_cycles` (subject k takes source
k mod 8), varied as walkers vary about a norm: each joint's mean angle moves by N(0, 3°), its
whole curve is scaled about that mean by N(1, 0.08) (range of motion), its first four harmonics
get N(0, 1.2°/k) added to each coefficient (shape), the left side the same as the right half a
cycle later; the cadence is N(105, 8) steps/min within 90–125 and the stride N(0.74, 0.05)
statures within 0.62–0.86 (adults' normal ranges). Its body: stature N(1.72, 0.09) m within
1.52–1.95, seen at :data:`PX_PER_M`, and build N(1, 0.1) within 0.8–1.25.

A subject's sequences differ as sessions on different days do: the subject's own cycle varied
again with every standard deviation times :data:`SESSION_SPREAD` (mean ±1.5°, range of motion
±4 %), the cadence by N(0, 3) steps/min and the stride by N(1, 0.03); and they differ in the
scene's seed (background, clothing texture, sensor noise), the phase at the first frame, the
direction (alternating) and the distance from the camera (stature in pixels × U(0.98, 1.02)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitrs import gait_cycles, synth

__all__ = ["PX_PER_M", "SCENE_SIZE", "SESSION_SPREAD", "Subject", "make_subjects", "sequences_of", "varied_cycle"]

PX_PER_M = 105.0
"""Pixels per metre at the walking plane: a 1.72 m subject is 181 px tall."""

SCENE_SIZE = (640, 288)
"""Image width and height: room for about four gait cycles in one crossing."""

SESSION_SPREAD = 0.5
"""Session-to-session variation of a subject's gait, as a share of the between-subject one."""

SESSION_CADENCE_SD = 3.0
"""Session-to-session standard deviation of a subject's cadence, steps/min."""

SESSION_STRIDE_SD = 0.03
"""Session-to-session relative standard deviation of a subject's stride length."""

_FIT_SAMPLES = 64
_VARIED_HARMONICS = 4
_SIDE_PAIRS = ((3, 0), (4, 1), (5, 2), (8, 6), (9, 7))  # right and left joint indices in JOINT_NAMES


@dataclass(frozen=True)
class Subject:
    """One synthetic subject: a name, a body (stature in metres, build) and a gait of their own."""

    name: str
    stature_m: float
    width: float
    cycle: gait_cycles.GaitCycle
    cadence: float
    stride_ratio: float


def _coefficients(cycle: gait_cycles.GaitCycle) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """a0 (joints), a and b (harmonics × joints) of ``cycle``, recovered exactly by an FFT."""
    spectrum = np.fft.rfft(cycle.angles(np.arange(_FIT_SAMPLES) / _FIT_SAMPLES), axis=0) / _FIT_SAMPLES
    harmonics = spectrum[1 : cycle.harmonics + 1]
    return spectrum[0].real, 2 * harmonics.real, -2 * harmonics.imag


def _entry(name: str, base: gait_cycles.GaitCycle, a0: np.ndarray, a: np.ndarray, b: np.ndarray) -> dict:
    """A catalogue entry (the shipped JSON's form) for a cycle with these coefficients."""
    return {
        "name": name,
        "description": f"Synthetic subject {name}, varied from {base.name}",
        "files": [{"path": f"gaitrs.gait_cycles {base.name}", "terms": "as that cycle's source"}],
        "derivation": ["gaitrs.recognition.gallery.varied_cycle"],
        "cadence_steps_per_min": None,
        "stride_ratio": None,
        "harmonics": base.harmonics,
        "rms_error_deg": {},
        "coefficients": {j: {"a0": float(a0[i]), "a": a[:, i].tolist(), "b": b[:, i].tolist()}
                         for i, j in enumerate(gait_cycles.JOINT_NAMES)},
    }


def varied_cycle(
    base: gait_cycles.GaitCycle, rng: np.random.Generator, name: str, spread: float = 1.0
) -> gait_cycles.GaitCycle:
    """``base`` varied as the module says (mean, range of motion and shape of each joint), every
    standard deviation times ``spread``."""
    a0, a, b = _coefficients(base)
    order = np.arange(1, base.harmonics + 1)
    later = (-1.0) ** order  # a harmonic's coefficients half a cycle later
    shape_sd = spread * np.where(order <= _VARIED_HARMONICS, 1.2 / order, 0.0)
    for right, left in _SIDE_PAIRS:
        offset, scale = rng.normal(0.0, 3.0 * spread), rng.normal(1.0, 0.08 * spread)
        da, db = rng.normal(0.0, 1.0, base.harmonics) * shape_sd, rng.normal(0.0, 1.0, base.harmonics) * shape_sd
        for joint, turn in ((right, 1.0), (left, later)):
            a0[joint] += offset
            a[:, joint] = scale * a[:, joint] + turn * da
            b[:, joint] = scale * b[:, joint] + turn * db
    return gait_cycles.GaitCycle(_entry(name, base, a0, a, b))


def _clipped(rng: np.random.Generator, mean: float, sd: float, low: float, high: float) -> float:
    return float(np.clip(rng.normal(mean, sd), low, high))


def make_subjects(count: int, seed: int = 0) -> list[Subject]:
    """``count`` subjects, reproducibly from ``seed``."""
    rng = np.random.default_rng(seed)
    sources = gait_cycles.available()
    subjects = []
    for k in range(count):
        name = f"s{k:02d}"
        cycle = varied_cycle(gait_cycles.load(sources[k % len(sources)]), rng, name)
        subjects.append(Subject(name, _clipped(rng, 1.72, 0.09, 1.52, 1.95), _clipped(rng, 1.0, 0.1, 0.8, 1.25),
                                cycle, _clipped(rng, 105.0, 8.0, 90.0, 125.0), _clipped(rng, 0.74, 0.05, 0.62, 0.86)))
    return subjects


def sequences_of(
    subject: Subject,
    count: int,
    seed: int,
    noise: float = 3.0,
    px_per_m: float = PX_PER_M,
    size: tuple[int, int] = SCENE_SIZE,
) -> list[tuple[synth.Walker, synth.Scene]]:
    """``count`` sequences of ``subject``: walker and scene, reproducibly from ``seed``; the
    camera sees ``px_per_m`` pixels per metre at the walking plane, in images of ``size``."""
    rng = np.random.default_rng(seed)
    width, height = size
    pairs = []
    for i in range(count):
        stature = subject.stature_m * px_per_m * rng.uniform(0.98, 1.02)
        cycle = varied_cycle(subject.cycle, rng, f"{subject.name}_{i}", SESSION_SPREAD)
        cadence = subject.cadence + rng.normal(0.0, SESSION_CADENCE_SD)
        stride = subject.stride_ratio * rng.normal(1.0, SESSION_STRIDE_SD)
        walker = synth.Walker(stature, subject.width, cycle, 1 if i % 2 == 0 else -1, cadence, stride,
                              float(rng.uniform()))
        pairs.append((walker, synth.Scene(width, height, noise=noise, seed=int(rng.integers(1 << 30)))))
    return pairs
