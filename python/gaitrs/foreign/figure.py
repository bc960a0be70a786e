"""The body's outlines in one frame: polygons in image pixels around a :class:`Skeleton`.

Each limb segment is a tapered outline of the person's own widths (:class:`Body`) with its
muscle bulge (quadriceps, calf, biceps, forearm) and rounded joints; the trunk is a smooth
closed profile with chest, belly, lumbar curve and buttocks, the pelvis below the hip joints
down to the crotch; the neck a short tapered segment, the head an ellipse with a nose and a
hair cap (long hair falls to the shoulders); the hand a mitten along the forearm; the shoe a
rounded sole with heel, instep and toe box. Garments use the same outlines made wider
(``inflate``, ``flare``) or cut short (``span``). Far-side limbs are drawn at their depth scale.
"""

from __future__ import annotations

import numpy as np

from gaitrs.foreign.anthropometry import Body
from gaitrs.foreign.kinematics import Skeleton, sole_profile
from gaitrs.foreign.shapes import direction, ellipse, limb, smooth_curve, upright

__all__ = ["TRUNK_BOTTOM", "TRUNK_TOP", "hair", "hand", "head", "limb_outline", "neck", "shoe", "sole_band", "trunk_band"]

# segment: (proximal joint, distal joint, limb, proximal width, distal width,
#           front bulge, back bulge (fractions of the proximal width), bulge position)
_LIMBS = {
    "thigh": ("hip", "knee", "leg", "hip_width", "knee_width", 0.10, 0.05, 0.35),
    "shank": ("knee", "ankle", "leg", "knee_width", "ankle_width", 0.02, None, 0.3),
    "upper_arm": ("shoulder", "elbow", "arm", "shoulder_width", "elbow_width", 0.12, 0.08, 0.5),
    "forearm": ("elbow", "wrist", "arm", "elbow_width", "wrist_width", 0.14, 0.12, 0.25),
}

# Trunk profile: (u along hip → shoulder in trunk lengths, share of a depth ahead of / behind
# the hip-shoulder line, the depth it is a share of).
_FRONT = [(-0.22, 0.10, "buttocks"), (-0.06, 0.40, "buttocks"), (0.28, 0.58, "belly"), (0.52, 0.53, "waist"),
          (0.80, 0.56, "chest"), (1.00, 0.40, "chest"), (1.10, 0.45, "neck_width")]
_BACK = [(-0.22, 0.22, "buttocks"), (-0.04, 0.62, "buttocks"), (0.18, 0.52, "buttocks"), (0.42, 0.40, "waist"),
         (0.76, 0.47, "chest"), (1.00, 0.44, "chest"), (1.10, 0.50, "neck_width")]
TRUNK_BOTTOM, TRUNK_TOP = -0.22, 1.10
"""The trunk outline's lowest and highest level, in trunk lengths from the hip joints."""


def limb_outline(
    body: Body, sk: Skeleton, segment: str, side: str, inflate: float = 0.0, flare: float = 0.0,
    span: tuple[float, float] = (0.0, 1.0),
) -> np.ndarray:
    """One limb segment's outline (``segment`` one of thigh, shank, upper_arm, forearm);
    ``inflate`` widens it by that many pixels each side (cloth),
    ``flare`` widens its distal end further (loose trousers), ``span`` cuts it short."""
    near, far, kind, w0, w1, front, back, at = _LIMBS[segment]
    k = sk.scale[f"{kind}_{side}"]
    r0, r1 = getattr(body, w0) / 2, getattr(body, w1) / 2
    if back is None:  # the calf: the shank's widest, behind, a third of the way down
        back_bulge = max(0.0, body.calf_width / 2 - (r0 + (r1 - r0) * at)) * 2.0
        front_bulge = front * 2 * r0
    else:
        front_bulge, back_bulge = front * 2 * r0, back * 2 * r0
    return limb(
        sk.joints[f"{near}_{side}"], sk.joints[f"{far}_{side}"], k * r0 + inflate, k * (r1 + flare) + inflate,
        sk.facing, k * front_bulge, k * back_bulge, at, span,
    )


def hand(body: Body, sk: Skeleton, side: str) -> np.ndarray:
    """The hand: a mitten from the wrist along the forearm, fingers curled a little forward."""
    k = sk.scale[f"arm_{side}"]
    phi = sk.phi[f"forearm_{side}"] + 12.0
    centre = sk.joints[f"wrist_{side}"] + k * 0.42 * body.hand * direction(phi, sk.facing)
    angle = np.degrees(np.arctan2(*direction(phi, sk.facing)[::-1]))
    return ellipse(centre, (k * 0.46 * body.hand, k * 0.5 * body.hand_width), float(angle), 20)


def _foot_frame(body: Body, sk: Skeleton, side: str, points: np.ndarray) -> np.ndarray:
    """Image points of foot-frame points (a toward the toe, b toward the sole) of one side."""
    k = sk.scale[f"leg_{side}"]
    along = direction(sk.phi[f"foot_{side}"], sk.facing)
    down = direction(sk.phi[f"foot_{side}"] - 90.0, sk.facing)
    return sk.joints[f"ankle_{side}"] + k * (points[:, :1] * along + points[:, 1:] * down)


def shoe(body: Body, sk: Skeleton, side: str, height: float = 1.0) -> np.ndarray:
    """The shoe: the sole of :func:`sole_profile`, an upper from the heel counter over the
    instep to a rounded toe box; ``height`` > 1 makes a boot."""
    toe, ah = body.foot - body.heel, body.ankle_height
    upper = np.array([
        [0.93 * toe, 0.30 * ah], [0.70 * toe, -0.05 * ah], [0.35 * toe, -0.40 * ah],
        [0.12 * toe, -0.85 * height * ah], [-0.55 * body.heel, -0.75 * height * ah], [-1.02 * body.heel, -0.05 * ah],
    ])
    return _foot_frame(body, sk, side, np.concatenate([sole_profile(body), upper]))


def sole_band(body: Body, sk: Skeleton, side: str, thickness: float = 0.28) -> np.ndarray:
    """The shoe's sole: a band along the bottom, ``thickness`` ankle heights deep."""
    sole = sole_profile(body)
    lifted = sole[::-1] - np.array([0.0, thickness * body.ankle_height])
    return _foot_frame(body, sk, side, np.concatenate([sole, lifted]))


def _profile(points: list[tuple[float, float, str]], body: Body, u: np.ndarray) -> np.ndarray:
    """One trunk profile's offset (px) from the hip-shoulder line at levels ``u``."""
    control = np.array([(level, share * getattr(body, depth)) for level, share, depth in points])
    curve = smooth_curve(control, closed=False, per_span=8)
    order = np.argsort(curve[:, 0])
    return np.interp(u, curve[order, 0], curve[order, 1])


def trunk_band(body: Body, sk: Skeleton, low: float = TRUNK_BOTTOM, high: float = TRUNK_TOP, inflate: float = 0.0) -> np.ndarray:
    """The trunk between levels ``low`` and ``high`` (trunk lengths above the hip joints);
    the bottom (crotch and gluteal fold) and top (neck base) are rounded when included."""
    lean = sk.phi["trunk"]
    up, ahead = upright(lean, sk.facing)
    u = np.linspace(max(low, TRUNK_BOTTOM), min(high, TRUNK_TOP), 24)
    front = _profile(_FRONT, body, u) + inflate
    back = _profile(_BACK, body, u) + inflate
    origin = sk.joints["pelvis"]
    at = origin + (u * body.trunk)[:, None] * up
    outline = [at + front[:, None] * ahead]
    if high >= TRUNK_TOP:
        outline.append(_cap(at[-1], front[-1], back[-1], ahead, up, 0.08 * body.trunk))
    outline.append((at - back[:, None] * ahead)[::-1])
    if low <= TRUNK_BOTTOM:
        outline.append(_cap(at[0], -back[0], -front[0], ahead, -up, 0.10 * body.trunk))
    return np.concatenate(outline)


def _cap(centre: np.ndarray, first: float, last: float, ahead: np.ndarray, out: np.ndarray, bulge: float) -> np.ndarray:
    """A rounded end from ``centre + first·ahead`` to ``centre − last·ahead``, bulging ``out``."""
    t = np.linspace(0.0, np.pi, 9)[1:-1]
    across = first + (-last - first) * (1 - np.cos(t)) / 2
    return centre + across[:, None] * ahead + (bulge * np.sin(t))[:, None] * out


def neck(body: Body, sk: Skeleton, inflate: float = 0.0) -> np.ndarray:
    """The neck, from the shoulder line's centre to the chin's level."""
    r = body.neck_width / 2 + inflate
    return limb(sk.joints["neck"], sk.joints["chin"], 1.1 * r, r, sk.facing, span=(0.0, 1.0))


def _head_frame(body: Body, sk: Skeleton) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The head's centre and its unit vectors up and ahead (the head leans a little forward)."""
    lean = sk.phi["trunk"] + 8.0
    return (sk.joints["head"], *upright(lean, sk.facing))


def _local(centre: np.ndarray, up: np.ndarray, ahead: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Image points of head-frame points (x ahead, y up)."""
    return centre + points[:, :1] * ahead + points[:, 1:] * up


def head(body: Body, sk: Skeleton) -> np.ndarray:
    """The head: an ellipse, its long axis front-to-back, with a nose on its face."""
    a, b = body.head_length / 2, 0.52 * body.head
    theta = np.radians(np.linspace(10.0, 330.0, 30))  # from the brow over the top, back and chin
    skull = np.stack([a * np.cos(theta), b * np.sin(theta)], -1)
    nose = np.array([[0.92 * a, -0.32 * b], [1.13 * a, -0.10 * b], [0.95 * a, 0.08 * b]])
    return _local(*_head_frame(body, sk), np.concatenate([skull, nose]))


def hair(body: Body, sk: Skeleton, length: float = 0.0, volume: float = 0.05) -> np.ndarray:
    """Hair over the top and back of the head down to a hairline (brow, temple, above and behind
    the ear, nape), ``volume`` head heights thick; ``length`` (0–1) lets it fall behind the
    neck, 1 reaching the shoulders."""
    a, b = body.head_length / 2, 0.52 * body.head
    grow = volume * body.head
    theta = np.radians(np.linspace(55.0, 215.0 + 15.0 * min(length, 1.0), 24))  # brow, top, back, nape
    outer = np.stack([(a + grow) * np.cos(theta), (b + grow) * np.sin(theta)], -1)
    parts = [outer]
    if length > 0.0:
        fall = b + length * (body.neck + 0.15 * body.head)
        parts.append(np.array([[-a - 0.6 * grow, -fall], [-0.5 * a, -fall]]))
    nape = np.array([[a * np.cos(theta[-1]), b * np.sin(theta[-1])]])
    brow = [a * np.cos(theta[0]), b * np.sin(theta[0])]
    hairline = np.array([[-0.45 * a, -0.35 * b], [-0.05 * a, 0.25 * b], [0.35 * a, 0.40 * b], brow])
    return _local(*_head_frame(body, sk), np.concatenate([*parts, nape, hairline]))
