"""Outline primitives in image pixels (x right, y down): tapered limbs, ellipses, smooth curves.

Every function returns a closed polygon as a float array of shape (N, 2), its points in order
(either winding), ready for :func:`cv2.fillPoly` once scaled and rounded.
"""

from __future__ import annotations

import numpy as np

__all__ = ["direction", "ellipse", "front_normal", "limb", "smooth_curve", "upright"]


def direction(phi_deg: np.ndarray | float, facing: int) -> np.ndarray:
    """Unit image vector of a segment at angle ``phi`` from straight down, + toward ``facing``
    (method.md §7): ``(facing·sin φ, cos φ)``, shape ``phi.shape + (2,)``."""
    phi = np.radians(np.asarray(phi_deg, dtype=float))
    return np.stack([facing * np.sin(phi), np.cos(phi)], axis=-1)


def upright(lean_deg: np.ndarray | float, facing: int) -> tuple[np.ndarray, np.ndarray]:
    """Unit image vectors ``up`` and ``ahead`` of a trunk leaning ``lean`` degrees from
    vertical, + forward (toward ``facing``): ``up`` is :func:`direction` of ``180 − lean``,
    ``ahead`` its normal on the front, :func:`direction` of ``90 − lean``."""
    lean = np.asarray(lean_deg, dtype=float)
    return direction(180.0 - lean, facing), direction(90.0 - lean, facing)


def front_normal(axis: np.ndarray, facing: int) -> np.ndarray:
    """The unit normal of a segment axis on its front side: for a segment hanging straight down,
    the facing direction; for a foot pointing forward, up."""
    return facing * np.array([axis[1], -axis[0]])


def _bump(u: np.ndarray, at: float) -> np.ndarray:
    """A smooth bump over [0, 1], zero at both ends, peaking (1) at ``at``."""
    warp = u ** (np.log(0.5) / np.log(np.clip(at, 0.05, 0.95)))
    return np.sin(np.pi * warp) ** 2


def _arc(centre: np.ndarray, radius: float, start: np.ndarray, sweep: float, n: int) -> np.ndarray:
    """Points on a circle from the unit vector ``start`` turning by ``sweep`` radians."""
    base = np.arctan2(start[1], start[0])
    theta = base + np.linspace(0.0, sweep, n)
    return centre + radius * np.stack([np.cos(theta), np.sin(theta)], axis=-1)


def limb(
    p0: np.ndarray,
    p1: np.ndarray,
    r0: float,
    r1: float,
    facing: int,
    front_bulge: float = 0.0,
    back_bulge: float = 0.0,
    bulge_at: float = 0.4,
    span: tuple[float, float] = (0.0, 1.0),
    samples: int = 10,
) -> np.ndarray:
    """A tapered segment from ``p0`` (radius ``r0``) to ``p1`` (radius ``r1``).

    The front and back outlines swell by ``front_bulge`` and ``back_bulge`` pixels at
    ``bulge_at`` along the segment (a calf, a biceps). ``span`` keeps only part of the segment
    (a sleeve, a trouser band): an end at 0 or 1 is rounded with a half circle of that end's
    radius (the joint), an end inside is cut straight across.
    """
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    length = float(np.hypot(*(p1 - p0)))
    axis = (p1 - p0) / length if length > 1e-9 else np.array([0.0, 1.0])
    normal = front_normal(axis, facing)
    u = np.linspace(span[0], span[1], samples)
    base = r0 + (r1 - r0) * u
    front = base + front_bulge * _bump(u, bulge_at)
    back = base + back_bulge * _bump(u, bulge_at)
    centre = p0 + u[:, None] * (p1 - p0)
    side_front = centre + front[:, None] * normal
    side_back = centre - back[:, None] * normal
    turn = np.pi * facing  # front → back round the distal end, back → front round the proximal
    parts = [side_front]
    if span[1] >= 1.0:
        parts.append(_arc(p1, r1, normal, turn, 9)[1:-1])
    parts.append(side_back[::-1])
    if span[0] <= 0.0:
        parts.append(_arc(p0, r0, -normal, turn, 9)[1:-1])
    return np.concatenate(parts)


def ellipse(centre: np.ndarray, half_axes: tuple[float, float], angle_deg: float = 0.0, samples: int = 28) -> np.ndarray:
    """An ellipse with half axes ``(a, b)``, ``a`` turned ``angle_deg`` from image +x (toward +y)."""
    theta = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    local = np.stack([half_axes[0] * np.cos(theta), half_axes[1] * np.sin(theta)], axis=-1)
    turn = np.radians(angle_deg)
    rotation = np.array([[np.cos(turn), -np.sin(turn)], [np.sin(turn), np.cos(turn)]])
    return np.asarray(centre, float) + local @ rotation.T


def smooth_curve(points: np.ndarray, closed: bool, per_span: int = 6) -> np.ndarray:
    """A Catmull–Rom spline through ``points`` (K, 2), ``per_span`` samples between each two."""
    pts = np.asarray(points, float)
    padded = np.concatenate([pts[-1:], pts, pts[:2]]) if closed else np.concatenate([pts[:1], pts, pts[-1:]])
    spans = len(pts) if closed else len(pts) - 1
    t = np.linspace(0.0, 1.0, per_span, endpoint=False)[:, None]
    out = []
    for i in range(spans):
        a, b, c, d = padded[i : i + 4]
        out.append(0.5 * ((2 * b) + (-a + c) * t + (2 * a - 5 * b + 4 * c - d) * t**2 + (-a + 3 * b - 3 * c + d) * t**3))
    if not closed:
        out.append(pts[-1:])
    return np.concatenate(out)
