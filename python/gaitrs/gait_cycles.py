"""Mean gait cycles of real walkers, for driving a synthetic walker.

Each cycle gives the ten joint angles of the contract (``shared/method.md`` §7) as a function of
phase: degrees, sagittal, in the lab frame (the body model's torso is upright), with phase 0 at
RIGHT foot initial contact and period 1. The curves are truncated Fourier series derived by
``tools/derive_gait_cycles.py`` from real recordings; every cycle names its source files and
their terms, and how it was derived.

>>> from gaitrs import gait_cycles
>>> cycle = gait_cycles.load("cgm23")
>>> cycle.angles([0.0, 0.5]).shape
(2, 10)
"""

from __future__ import annotations

import json
from functools import cache
from importlib import resources

import numpy as np

__all__ = ["JOINT_NAMES", "GaitCycle", "available", "load"]

JOINT_NAMES: tuple[str, ...] = (
    "hip_l", "knee_l", "ankle_l", "hip_r", "knee_r", "ankle_r",
    "shoulder_l", "elbow_l", "shoulder_r", "elbow_r",
)
"""The ten joint angles in contract order (the columns of :meth:`GaitCycle.angles`)."""


class GaitCycle:
    """One source's mean gait cycle as a truncated Fourier series per joint.

    ``angle(p) = a0 + Σ_k a_k cos(2πkp) + b_k sin(2πkp)`` for ``k = 1 … harmonics``.

    Attributes:
        name: short identifier, as listed by :func:`available`.
        source: what was recorded, the files it came from and their terms.
        derivation: how the curves were derived from those files, step by step.
        cadence: steps per minute, or ``None`` where the source does not say.
        stride_ratio: stride length (two steps) as a fraction of stature, or ``None``.
        harmonics: number of harmonics in each joint's series.
        rms_error: per joint, the RMS difference (deg) between the series and the source curve.
    """

    def __init__(self, entry: dict) -> None:
        """Build from one ``sources`` entry of the shipped JSON."""
        self.name: str = entry["name"]
        files = "; ".join(f"{f['path']} ({f['terms']})" for f in entry["files"])
        self.source: str = f"{entry['description']}. Files: {files}"
        self.derivation: tuple[str, ...] = tuple(entry["derivation"])
        self.cadence: float | None = entry["cadence_steps_per_min"]
        self.stride_ratio: float | None = entry["stride_ratio"]
        self.harmonics: int = entry["harmonics"]
        self.rms_error: dict[str, float] = dict(entry["rms_error_deg"])
        coef = [entry["coefficients"][j] for j in JOINT_NAMES]
        self._a0 = np.array([c["a0"] for c in coef])
        self._a = np.array([c["a"] for c in coef]).T  # (harmonics, 10)
        self._b = np.array([c["b"] for c in coef]).T

    def angles(self, phase: float | np.ndarray) -> np.ndarray:
        """Joint angles (deg) at ``phase``: an array of shape ``phase.shape + (10,)``.

        ``phase`` is any real number or array of them; the cycle has period 1, phase 0 being
        right foot initial contact. Columns follow :data:`JOINT_NAMES`.
        """
        p = np.asarray(phase, dtype=float)[..., None]
        arg = 2.0 * np.pi * p * np.arange(1, self.harmonics + 1)
        return self._a0 + np.cos(arg) @ self._a + np.sin(arg) @ self._b

    def joint(self, name: str, phase: float | np.ndarray) -> np.ndarray:
        """One joint's angle (deg) at ``phase``, shape ``phase.shape``; ``name`` from
        :data:`JOINT_NAMES`."""
        if name not in JOINT_NAMES:
            raise ValueError(f"unknown joint {name!r}; expected one of {JOINT_NAMES}")
        return self.angles(phase)[..., JOINT_NAMES.index(name)]

    def __repr__(self) -> str:
        return f"GaitCycle({self.name!r})"


@cache
def _catalogue() -> dict[str, dict]:
    """The shipped JSON's sources by name."""
    text = resources.files("gaitrs.data").joinpath("gait_cycles.json").read_text("utf-8")
    return {entry["name"]: entry for entry in json.loads(text)["sources"]}


def available() -> list[str]:
    """Names of the shipped gait cycles, in the order they were derived."""
    return list(_catalogue())


def load(name: str) -> GaitCycle:
    """The gait cycle called ``name`` (one of :func:`available`)."""
    try:
        return GaitCycle(_catalogue()[name])
    except KeyError:
        raise ValueError(f"unknown gait cycle {name!r}; available: {available()}") from None
