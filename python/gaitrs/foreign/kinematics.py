"""Where each joint is drawn: 2-D forward kinematics from the contract's angles, on the floor.

Conventions (method.md §7): image pixels, x right, y down; a segment at angle φ from straight
down (+ = distal end toward the facing) points along ``(facing·sin φ, cos φ)``. From the ten
angles: φ(thigh) = hip, φ(shank) = hip − knee, φ(foot, heel → toe) = ankle + φ(shank) + 90,
φ(upper arm) = shoulder, φ(forearm) = shoulder + elbow; the trunk leans ``trunk`` degrees from
vertical, forward +, about the pelvis.

The body is first built in the walking plane ("world" pixels, the plane through the pelvis
seen at unit scale), the near and far limbs then pushed apart in depth: each side is seen
through its own scale ``k = 1 / (1 + z / distance)`` about the view's centre (its vanishing
point), ``z = ∓ separation / 2`` for the near and far side. A uniform scale keeps every segment
angle, so the angles drawn are the angles driven; it moves the far hip and shoulder a pixel or
two off the near ones and makes the far limbs a few per cent smaller, as a lens does. The
pelvis rotates a few degrees with the legs (the hip of the leg ahead comes forward).

On the floor: in every frame the lowest point of either sole touches the floor line, and the
pelvis advances so that the point of the stance foot (the lower one) touching the floor does not
move from one frame to the next: the walker's speed comes from its own legs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gaitrs.errors import InvalidInputError
from gaitrs.foreign.anthropometry import Body
from gaitrs.foreign.shapes import direction, upright

__all__ = ["SIDES", "Skeleton", "View", "near_side", "pose_track", "sole_profile"]

SIDES: tuple[str, ...] = ("l", "r")
"""The subject's sides, in the contract's order."""

_PELVIS_ROTATION = 0.12  # degrees of pelvis rotation per degree of hip angle difference
_SHOULDER_COUNTER = 0.5  # the shoulders turn against the pelvis, by this share


@dataclass(frozen=True)
class View:
    """How the walking plane is seen.

    Attributes:
        floor_row: image row where the floor meets the walking plane (the pelvis's plane).
        centre: ``(x, y)`` image point the depth scale is about (the camera's axis: the
            image's centre column, at the camera's eye height).
        distance: camera distance in walking-plane pixels (larger = flatter, less depth).
    """

    floor_row: float
    centre: tuple[float, float]
    distance: float

    def scale(self, depth: float) -> float:
        """How much larger than the walking plane a point ``depth`` pixels nearer (−) or
        farther (+) from the camera is drawn."""
        return 1.0 / (1.0 + depth / self.distance)

    def project(self, world: np.ndarray, depth: float) -> np.ndarray:
        """Image position of walking-plane points ``world`` (…, 2) at ``depth``."""
        centre = np.asarray(self.centre, float)
        return centre + self.scale(depth) * (np.asarray(world, float) - centre)


@dataclass(frozen=True)
class Skeleton:
    """One frame's joint centres in the image.

    ``joints`` maps names to image points (2,): ``pelvis`` (midpoint of the two hip joints
    drawn: the contract's x, y), ``neck`` (the shoulder line's centre), ``chin``, ``head``
    (centre of the head), and for each side ``s`` in ``l``/``r``: ``hip_s``, ``knee_s``,
    ``ankle_s``, ``heel_s``, ``toe_s`` (sole at the heel's back and the toe's tip),
    ``shoulder_s``, ``elbow_s``, ``wrist_s``, and ``sole_s`` (K, 2), the points of
    :func:`sole_profile`. ``phi`` maps segment names (``thigh_s``, ``shank_s``, ``foot_s``,
    ``upper_arm_s``, ``forearm_s``, ``trunk``) to their angle φ in degrees; ``scale`` maps
    ``leg_s`` and ``arm_s`` to that limb's depth scale; ``near`` is the side nearer the camera.
    """

    facing: int
    joints: dict[str, np.ndarray]
    phi: dict[str, float]
    scale: dict[str, float]
    near: str


def near_side(facing: int) -> str:
    """The side turned to the camera: the right when facing image right (+1), else the left."""
    return "r" if facing > 0 else "l"


def sole_profile(body: Body, samples: int = 7) -> np.ndarray:
    """Points of the shoe's sole in the foot's frame, heel to toe, shape (K, 2): ``a`` along
    the foot from the ankle joint toward the toe, ``b`` toward the sole (``b = ankle_height`` on
    the flat part). The heel and the toe are rounded."""
    toe = body.foot - body.heel
    heel_r, toe_r = 0.6 * body.ankle_height, 0.5 * body.ankle_height
    t = np.linspace(0.0, np.pi / 2, samples)
    heel = np.stack([-body.heel + heel_r * (1 - np.cos(t)), body.ankle_height - heel_r * (1 - np.sin(t))], -1)
    tip = np.stack([toe - toe_r * (1 - np.cos(t[::-1])), body.ankle_height - toe_r * (1 - np.sin(t[::-1]))], -1)
    return np.concatenate([heel, tip])


def _segments(body: Body, angles: np.ndarray, trunk: np.ndarray, facing: int) -> dict[str, np.ndarray]:
    """Segment angles φ (n,) by name, and the trunk lean."""
    phi: dict[str, np.ndarray] = {"trunk": trunk}
    for i, side in enumerate(SIDES):
        hip, knee, ankle = angles[:, 3 * i], angles[:, 3 * i + 1], angles[:, 3 * i + 2]
        phi[f"thigh_{side}"] = hip
        phi[f"shank_{side}"] = hip - knee
        phi[f"foot_{side}"] = ankle + hip - knee + 90.0
        shoulder, elbow = angles[:, 6 + 2 * i], angles[:, 7 + 2 * i]
        phi[f"upper_arm_{side}"] = shoulder
        phi[f"forearm_{side}"] = shoulder + elbow
    return phi


def _body_frame(body: Body, phi: dict[str, np.ndarray], facing: int, near: str) -> dict[str, np.ndarray]:
    """Joint positions (n, 2) relative to the pelvis in the walking plane, and sole points
    (n, K, 2) under ``sole_l``/``sole_r``."""
    far = "l" if near == "r" else "r"
    up = upright(phi["trunk"], facing)[0]
    rotation = np.radians(_PELVIS_ROTATION * (phi[f"thigh_{near}"] - phi[f"thigh_{far}"]))
    shift = {near: 1.0, far: -1.0}
    profile = sole_profile(body)
    joints: dict[str, np.ndarray] = {"neck": body.trunk * up}
    lean = phi["trunk"] + 8.0  # the head is carried a little forward of the trunk's line
    head_up, head_ahead = upright(lean, facing)
    joints["chin"] = joints["neck"] + body.neck * head_up
    joints["head"] = joints["chin"] + 0.5 * body.head * head_up + 0.12 * body.head_length * head_ahead
    for side in SIDES:
        offset = np.sin(rotation)[:, None] * np.array([facing, 0.0]) * shift[side]
        hip = 0.5 * body.hip_separation * offset
        knee = hip + body.thigh * direction(phi[f"thigh_{side}"], facing)
        ankle = knee + body.shank * direction(phi[f"shank_{side}"], facing)
        along = direction(phi[f"foot_{side}"], facing)
        down = direction(phi[f"foot_{side}"] - 90.0, facing)
        sole = ankle[:, None] + profile[None, :, :1] * along[:, None] + profile[None, :, 1:] * down[:, None]
        shoulder = joints["neck"] - _SHOULDER_COUNTER * 0.5 * body.shoulder_separation * offset
        elbow = shoulder + body.upper_arm * direction(phi[f"upper_arm_{side}"], facing)
        wrist = elbow + body.forearm * direction(phi[f"forearm_{side}"], facing)
        joints |= {f"hip_{side}": hip, f"knee_{side}": knee, f"ankle_{side}": ankle, f"sole_{side}": sole}
        joints |= {f"heel_{side}": sole[:, 0], f"toe_{side}": sole[:, -1]}
        joints |= {f"shoulder_{side}": shoulder, f"elbow_{side}": elbow, f"wrist_{side}": wrist}
    return joints


def _pelvis_path(joints: dict[str, np.ndarray], floor_row: float, start_x: float, facing: int) -> np.ndarray:
    """Pelvis position (n, 2) in the walking plane: the lowest sole point on the floor, the
    stance foot's contact point not sliding between frames.

    The stance passes to the other foot when that foot is not swinging forward (relative to the
    pelvis) and is the lower, or the stance foot has begun to swing forward; the pelvis never
    moves backward (a toe that scrapes the floor as it swings slides along it)."""
    soles = {side: joints[f"sole_{side}"] for side in SIDES}  # (n, K, 2) each
    lowest = {side: soles[side][..., 1].max(axis=1) for side in SIDES}
    y = floor_row - np.maximum(lowest["l"], lowest["r"])
    x = np.empty_like(y)
    x[0] = start_x
    stance = "l" if lowest["l"][0] >= lowest["r"][0] else "r"
    for t in range(1, len(y)):
        other = "r" if stance == "l" else "l"
        if _forward_motion(soles[other], t, facing) <= 0.0:
            swinging = _forward_motion(soles[stance], t, facing) > 0.0
            if swinging or lowest[other][t] > lowest[stance][t]:
                stance = other
        forward = _forward_motion(soles[stance], t, facing)
        x[t] = x[t - 1] - facing * min(forward, 0.0)
    return np.stack([x, y], axis=-1)


def _forward_motion(sole: np.ndarray, t: int, facing: int) -> float:
    """How far forward (toward the facing) relative to the pelvis a sole's point now lowest
    moved since the frame before."""
    contact = int(np.argmax(sole[t, :, 1]))
    return facing * float(sole[t, contact, 0] - sole[t - 1, contact, 0])


def pose_track(
    body: Body, angles: np.ndarray, trunk: np.ndarray, facing: int, view: View, start_x: float
) -> list[Skeleton]:
    """The skeleton drawn in each frame of a walk driven by ``angles`` (n, 10, contract order,
    degrees) and ``trunk`` (n,), the pelvis starting at walking-plane column ``start_x``."""
    angles, trunk = _check(angles, trunk, facing)
    near = near_side(facing)
    phi = _segments(body, angles, trunk, facing)
    local = _body_frame(body, phi, facing, near)
    pelvis = _pelvis_path(local, view.floor_row, start_x, facing)
    depth = {near: -0.5, "l" if near == "r" else "r": 0.5}
    frames = []
    arm_joints = ("shoulder", "elbow", "wrist")
    scale = {}
    for side in SIDES:
        scale[f"leg_{side}"] = view.scale(depth[side] * body.hip_separation)
        scale[f"arm_{side}"] = view.scale(depth[side] * body.shoulder_separation)
    frames = []
    for t in range(len(trunk)):
        joints = {}
        for name, value in local.items():
            stem, _, side = name.rpartition("_")
            if side not in SIDES:
                joints[name] = view.project(pelvis[t] + value[t], 0.0)
                continue
            separation = body.shoulder_separation if stem in arm_joints else body.hip_separation
            joints[name] = view.project(pelvis[t] + value[t], depth[side] * separation)
        joints["pelvis"] = 0.5 * (joints["hip_l"] + joints["hip_r"])
        frames.append(Skeleton(facing, joints, {k: float(v[t]) for k, v in phi.items()}, scale, near))
    return frames


def _check(angles: np.ndarray, trunk: np.ndarray, facing: int) -> tuple[np.ndarray, np.ndarray]:
    angles, trunk = np.asarray(angles, float), np.asarray(trunk, float)
    if facing not in (1, -1):
        raise InvalidInputError(f"facing must be +1 or -1, got {facing}")
    if angles.ndim != 2 or angles.shape[1] != 10 or len(angles) < 1:
        raise InvalidInputError(f"angles must have shape (n, 10) with n >= 1, got {angles.shape}")
    if trunk.shape != (len(angles),):
        raise InvalidInputError(f"trunk must have shape ({len(angles)},), got {trunk.shape}")
    if not (np.isfinite(angles).all() and np.isfinite(trunk).all()):
        raise InvalidInputError("angles and trunk must be finite")
    return angles, trunk
