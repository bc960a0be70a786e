"""Body proportions of one person, drawn from anthropometric tables.

Lengths and sagittal widths are tabled as fractions of stature. The length means are the
segment proportions of Drillis & Contini (1966, *Body segment parameters*, Report 1166-03, New
York University), as reproduced in D. A. Winter, *Biomechanics and Motor Control of Human
Movement* (4th ed., 2009), Fig. 4.1: thigh 0.245, shank 0.246, foot 0.152, upper arm 0.186,
forearm 0.146, hand 0.108, ankle height 0.039, hip 0.530, shoulder 0.818 and chin 0.870 of
stature. The sagittal depths (thigh, calf, chest, abdomen, buttock, head length) follow the
means of the 1988 US Army survey (Gordon et al., ANSUR, Natick TR-89/044) and NASA-STD-3000
Vol. I §3 divided by stature; these and every standard deviation are rounded, not copied
digit for digit: each length's SD is about 3–4 % of its mean (the scatter of a segment's share
of stature), each width's about 7 % plus a build factor that runs from thin to heavy.

Every length and width is drawn independently within ±2 SD; the vertical chain (ankle height,
shank, thigh, trunk, neck, head) is then rescaled so that the person stands exactly at the
stature asked for.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from gaitrs.errors import InvalidInputError

__all__ = ["SEXES", "Body"]

SEXES: tuple[str, ...] = ("female", "male")
"""The sexes :meth:`Body.draw` knows (they shift a few widths)."""

# name: (mean, SD) as fractions of stature.
_CHAIN = {
    "ankle_height": (0.039, 0.0025),
    "shank": (0.246, 0.009),
    "thigh": (0.245, 0.009),
    "trunk": (0.288, 0.010),
    "neck": (0.052, 0.004),
    "head": (0.130, 0.005),
}
_LIMBS = {
    "foot": (0.152, 0.006),
    "heel": (0.032, 0.003),
    "upper_arm": (0.186, 0.007),
    "forearm": (0.146, 0.006),
    "hand": (0.108, 0.004),
}
# sagittal widths (front-to-back thickness seen from the side); sex adds its offset
_WIDTHS = {
    "hip_width": (0.098, 0.0),
    "knee_width": (0.058, 0.0),
    "calf_width": (0.064, 0.0),
    "ankle_width": (0.040, 0.0),
    "shoulder_width": (0.062, -0.004),
    "elbow_width": (0.044, -0.003),
    "wrist_width": (0.029, -0.002),
    "hand_width": (0.050, -0.003),
    "neck_width": (0.066, -0.006),
    "head_length": (0.113, -0.002),
    "chest": (0.132, 0.004),
    "waist": (0.112, -0.004),
    "belly": (0.120, 0.0),
    "buttocks": (0.134, 0.010),
}
_WIDTH_SD = 0.07
_BELLY_BUILD = 0.30  # the belly grows with build beyond the other widths
_SEPARATIONS = {"hip_separation": (0.110, 0.006), "shoulder_separation": (0.205, 0.010)}


@dataclass(frozen=True)
class Body:
    """One person's proportions, in pixels at the walking plane.

    Lengths run between joint centres: ``thigh`` hip to knee, ``shank`` knee to ankle,
    ``trunk`` hip to shoulder joint (along the trunk), ``neck`` shoulder joint to the chin's
    level, ``head`` chin to vertex, ``upper_arm`` shoulder to elbow, ``forearm`` elbow to wrist,
    ``hand`` wrist to fingertip. ``foot`` is the heel-to-toe length, ``heel`` how far the heel
    reaches behind the ankle joint, ``ankle_height`` the ankle joint's height above the sole.

    Widths (``*_width``, ``chest`` …) are sagittal thicknesses as seen from the side, at the
    named level: ``hip_width`` the upper thigh, ``knee_width``, ``calf_width`` (the calf's
    widest, a third down the shank), ``ankle_width``; ``shoulder_width`` the upper arm at the
    shoulder, ``elbow_width``, ``wrist_width``, ``hand_width`` (the palm's breadth);
    ``chest``, ``waist``, ``belly`` and ``buttocks`` the trunk's depth at those levels.
    ``hip_separation`` and ``shoulder_separation`` are the distances, across the body (in
    depth), between the two hip joints and the two shoulder joints.
    """

    stature: float
    sex: str
    build: float
    ankle_height: float
    shank: float
    thigh: float
    trunk: float
    neck: float
    head: float
    foot: float
    heel: float
    upper_arm: float
    forearm: float
    hand: float
    hip_width: float
    knee_width: float
    calf_width: float
    ankle_width: float
    shoulder_width: float
    elbow_width: float
    wrist_width: float
    hand_width: float
    neck_width: float
    head_length: float
    chest: float
    waist: float
    belly: float
    buttocks: float
    hip_separation: float
    shoulder_separation: float

    @classmethod
    def draw(cls, rng: np.random.Generator, stature: float, sex: str = "male", build: float = 0.0) -> Body:
        """A person ``stature`` pixels tall, each proportion drawn within ±2 SD of the tables.

        ``build`` runs from -1 (thin) to +1 (heavy) and scales every width (the belly most).
        """
        _check(stature, sex, build)
        female = sex == "female"
        values: dict[str, float] = {}
        for name, (mean, sd) in (_CHAIN | _LIMBS | _SEPARATIONS).items():
            values[name] = stature * (mean + sd * _deviate(rng))
        if female:
            values["shoulder_separation"] -= 0.012 * stature
        chain = sum(values[name] for name in _CHAIN)
        for name in _CHAIN:
            values[name] *= stature / chain
        for name, (mean, female_offset) in _WIDTHS.items():
            grow = 1.0 + (0.18 + (_BELLY_BUILD if name == "belly" else 0.0)) * build
            share = mean + (female_offset if female else 0.0)
            values[name] = stature * share * grow * (1.0 + _WIDTH_SD * _deviate(rng))
        return cls(stature=float(stature), sex=sex, build=float(build), **values)

    @classmethod
    def from_dict(cls, values: dict) -> Body:
        """The body :meth:`to_dict` described."""
        return cls(**values)

    def to_dict(self) -> dict:
        """Every proportion by name (JSON-ready)."""
        return dataclasses.asdict(self)


def _deviate(rng: np.random.Generator) -> float:
    """A standard normal deviate clipped to ±2."""
    return float(np.clip(rng.standard_normal(), -2.0, 2.0))


def _check(stature: float, sex: str, build: float) -> None:
    if not (np.isfinite(stature) and 20.0 <= stature <= 5000.0):
        raise InvalidInputError(f"stature must be 20 to 5000 px, got {stature}")
    if sex not in SEXES:
        raise InvalidInputError(f"sex must be one of {SEXES}, got {sex!r}")
    if not (np.isfinite(build) and -1.0 <= build <= 1.0):
        raise InvalidInputError(f"build must be within [-1, 1], got {build}")
