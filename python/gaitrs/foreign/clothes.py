"""What a person wears and carries, and the painted layers it makes of one frame.

An :class:`Outfit` is drawn per person: skin and hair; a shirt whose sleeves are its own colour
(long, or short with the forearm bare); trousers of one colour on both legs (tight, or loose and
flared at the hem), or a skirt over bare or tighted legs; a coat to mid-thigh or the knee on
some; shoes or boots; a shoulder bag or a backpack on some. The far limbs are the near limbs'
colours unless ``far_shade`` < 1 darkens them, as a shadow would. :func:`dress` turns an outfit,
a body and a skeleton into :class:`Layer` s, far to near, for :mod:`gaitrs.foreign.paint`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import cv2
import numpy as np

from gaitrs.foreign import figure
from gaitrs.foreign.anthropometry import Body
from gaitrs.foreign.kinematics import Skeleton
from gaitrs.foreign.shapes import direction, limb, upright

__all__ = ["BAGS", "Layer", "Outfit", "dress"]

BAGS: tuple[str, ...] = ("none", "shoulder", "backpack")
"""What a person may carry."""

_SKIN = [(190, 205, 238), (160, 185, 228), (130, 160, 205), (100, 130, 175), (70, 95, 140), (50, 68, 100)]
_HAIR = [(22, 22, 26), (30, 42, 66), (45, 70, 105), (95, 150, 195), (150, 150, 155), (40, 65, 140)]
_CLOTH = [(40, 40, 45), (60, 60, 62), (110, 110, 112), (150, 150, 152), (200, 200, 200), (120, 70, 40),
          (140, 100, 60), (70, 50, 30), (60, 90, 150), (40, 40, 150), (60, 130, 80), (150, 150, 110),
          (80, 120, 160), (170, 160, 200), (110, 140, 170), (30, 30, 90)]
_WAIST = 0.16  # trunk lengths above the hip joints where trousers and skirts begin


@dataclass(frozen=True)
class Layer:
    """One painted region: its outline (N, 2) image pixels, BGR colour, how strongly the cloth
    texture marks it (0 = flat) and which texture it takes."""

    outline: np.ndarray
    colour: tuple[float, float, float]
    texture: float
    material: str


@dataclass(frozen=True)
class Outfit:
    """One person's clothes, colours BGR 0–255.

    Attributes:
        skin, hair: colours; ``hair_length`` 0 (short) to 1 (to the shoulders), ``hair_volume``
            the hair's thickness in head heights.
        shirt: shirt colour (its sleeves too); ``long_sleeves`` or short ones to mid upper arm.
        lower: ``"trousers"`` or ``"skirt"``; ``lower_colour`` its colour; ``loose`` flares
            trousers; ``skirt_hem`` the skirt's length in thigh lengths; ``legs`` the colour of
            the legs below a skirt (skin or tights).
        coat: a coat's colour or ``None``; ``coat_hem`` its length in thigh lengths (0.5 is
            mid-thigh, 1 the knee).
        shoes: colour; ``boot`` 1 for shoes, up to 2.5 for boots.
        far_shade: colour factor of the far limbs (1 = as the near ones).
        bag: one of :data:`BAGS`; ``bag_colour``; ``bag_near`` whether a shoulder bag hangs on
            the near side.
        texture: cloth texture strength (relative brightness variation).
    """

    skin: tuple[float, float, float]
    hair: tuple[float, float, float]
    hair_length: float
    hair_volume: float
    shirt: tuple[float, float, float]
    long_sleeves: bool
    lower: str
    lower_colour: tuple[float, float, float]
    loose: bool
    skirt_hem: float
    legs: tuple[float, float, float]
    coat: tuple[float, float, float] | None
    coat_hem: float
    shoes: tuple[float, float, float]
    boot: float
    far_shade: float
    bag: str
    bag_colour: tuple[float, float, float]
    bag_near: bool
    texture: float

    @classmethod
    def draw(cls, rng: np.random.Generator, sex: str = "male") -> Outfit:
        """A random outfit: skirts and long hair more often on women, a coat on one in five, a
        bag on one in three, the far limbs darker on one in four."""
        female = sex == "female"
        skin = _pick(rng, _SKIN)
        long_hair = female and rng.random() < 0.7
        skirt = female and rng.random() < 0.4
        coat = _pick(rng, _CLOTH) if rng.random() < 0.2 else None
        boot = float(rng.uniform(1.5, 2.5)) if rng.random() < 0.2 else 1.0
        far_shade = float(rng.uniform(0.75, 0.9)) if rng.random() < 0.25 else 1.0
        legs = skin if rng.random() < 0.5 else _pick(rng, _CLOTH[:3])
        return cls(
            skin=skin, hair=_pick(rng, _HAIR), hair_length=float(rng.uniform(0.3, 1.0)) if long_hair else 0.0,
            hair_volume=float(rng.uniform(0.02, 0.08)), shirt=_pick(rng, _CLOTH),
            long_sleeves=bool(rng.random() < 0.6), lower="skirt" if skirt else "trousers",
            lower_colour=_pick(rng, _CLOTH), loose=bool(rng.random() < 0.3), skirt_hem=float(rng.uniform(0.5, 1.15)),
            legs=legs, coat=coat, coat_hem=float(rng.uniform(0.5, 1.0)), shoes=_pick(rng, _CLOTH[:8]), boot=boot,
            far_shade=far_shade, bag=str(rng.choice(BAGS, p=[0.67, 0.2, 0.13])), bag_colour=_pick(rng, _CLOTH),
            bag_near=bool(rng.random() < 0.5), texture=float(rng.uniform(0.03, 0.10)),
        )

    @classmethod
    def from_dict(cls, values: dict) -> Outfit:
        """The outfit :meth:`to_dict` described."""
        colours = {k: tuple(v) if isinstance(v, list) else v for k, v in values.items()}
        return cls(**colours)

    def to_dict(self) -> dict:
        """Every field by name (JSON-ready)."""
        return dataclasses.asdict(self)


def _pick(rng: np.random.Generator, colours: list[tuple[int, int, int]]) -> tuple[float, float, float]:
    """One of ``colours``, varied by a few levels per channel."""
    base = np.asarray(colours[int(rng.integers(len(colours)))], float)
    return tuple(float(c) for c in np.clip(base + rng.normal(0.0, 8.0, 3), 0, 255))


def _shade(colour: tuple[float, float, float], factor: float) -> tuple[float, float, float]:
    return tuple(float(c) * factor for c in colour)


def _arm(outfit: Outfit, body: Body, sk: Skeleton, side: str, shade: float) -> list[Layer]:
    """An arm: skin, then its sleeve (the coat's if a coat is worn)."""
    skin = _shade(outfit.skin, shade)
    sleeve = _shade(outfit.coat if outfit.coat is not None else outfit.shirt, shade)
    inflate = 0.012 * body.stature if outfit.coat is not None else 0.004 * body.stature
    layers = [Layer(figure.limb_outline(body, sk, s, side), skin, 0.0, "skin") for s in ("upper_arm", "forearm")]
    layers.append(Layer(figure.hand(body, sk, side), skin, 0.0, "skin"))
    long_sleeves = outfit.long_sleeves or outfit.coat is not None
    span = (0.0, 1.0) if long_sleeves else (0.0, 0.55)
    layers.append(Layer(figure.limb_outline(body, sk, "upper_arm", side, inflate, span=span), sleeve, outfit.texture, "shirt"))
    if long_sleeves:
        cuff = figure.limb_outline(body, sk, "forearm", side, inflate, span=(0.0, 0.93))
        layers.append(Layer(cuff, sleeve, outfit.texture, "shirt"))
    return layers


def _leg(outfit: Outfit, body: Body, sk: Skeleton, side: str, shade: float) -> list[Layer]:
    """A leg: trousers (or bare or tighted legs under a skirt), then the shoe and its sole."""
    trousers = outfit.lower == "trousers"
    colour = _shade(outfit.lower_colour if trousers else outfit.legs, shade)
    material = "trousers" if trousers else "legs"
    texture = outfit.texture if trousers else 0.0
    loose = trousers and outfit.loose
    inflate = (0.008 if loose else 0.003) * body.stature if trousers else 0.0
    flare = 0.016 * body.stature if loose else 0.0
    hem = (0.0, 0.995) if trousers else (0.0, 1.0)  # a trouser leg is cut straight at the ankle
    thigh = figure.limb_outline(body, sk, "thigh", side, inflate)
    shank = figure.limb_outline(body, sk, "shank", side, inflate, flare, span=hem)
    layers = [Layer(thigh, colour, texture, material), Layer(shank, colour, texture, material)]
    if trousers:
        layers.append(_knee_fold(body, sk, side, _shade(colour, 0.8)))
    shoes = _shade(outfit.shoes, shade)
    layers.append(Layer(figure.shoe(body, sk, side, outfit.boot), shoes, 0.0, "shoes"))
    layers.append(Layer(figure.sole_band(body, sk, side), _shade(shoes, 0.6), 0.0, "shoes"))
    return layers


def _knee_fold(body: Body, sk: Skeleton, side: str, colour: tuple[float, float, float]) -> Layer:
    """A crease across the back of the knee, deeper the more the knee bends."""
    knee, ankle = sk.joints[f"knee_{side}"], sk.joints[f"ankle_{side}"]
    bend = np.clip((sk.phi[f"thigh_{side}"] - sk.phi[f"shank_{side}"]) / 60.0, 0.15, 1.0)
    back = -direction(sk.phi[f"shank_{side}"] + 90.0, sk.facing) * 0.45 * body.knee_width
    start = knee + back + 0.06 * (ankle - knee)
    end = knee + 0.2 * back + (0.06 + 0.1 * bend) * (ankle - knee)
    return Layer(limb(start, end, 0.5, 0.4, sk.facing), colour, 0.0, "fold")


def _hull(outlines: list[np.ndarray]) -> np.ndarray:
    """The convex hull of several outlines (a skirt's or a coat's drape across both legs)."""
    points = np.concatenate(outlines).astype(np.float32)
    return cv2.convexHull(points)[:, 0, :].astype(float)


def _drape(body: Body, sk: Skeleton, hem: float, inflate: float, flare: float) -> np.ndarray:
    """A garment hanging from the waist over both thighs to ``hem`` thigh lengths."""
    pieces = [figure.trunk_band(body, sk, figure.TRUNK_BOTTOM, _WAIST + 0.1, inflate)]
    for side in ("l", "r"):
        thigh = figure.limb_outline(body, sk, "thigh", side, inflate, flare, span=(0.0, min(hem, 0.999)))
        pieces.append(thigh)
        if hem > 1.0:
            pieces.append(figure.limb_outline(body, sk, "shank", side, inflate + flare, span=(0.0, hem - 1.0)))
    return _hull(pieces)


def _trunk(outfit: Outfit, body: Body, sk: Skeleton) -> list[Layer]:
    """Pelvis (trousers or skirt), shirt, neck, head and hair."""
    lower = outfit.lower_colour
    material = "trousers" if outfit.lower == "trousers" else "skirt"
    pelvis = figure.trunk_band(body, sk, figure.TRUNK_BOTTOM, _WAIST + 0.04, 0.004 * body.stature)
    shirt = figure.trunk_band(body, sk, _WAIST - 0.12, figure.TRUNK_TOP, 0.006 * body.stature)  # untucked
    return [
        Layer(pelvis, lower, outfit.texture, material),
        Layer(shirt, outfit.shirt, outfit.texture, "shirt"),
        Layer(figure.neck(body, sk), outfit.skin, 0.0, "skin"),
        Layer(figure.head(body, sk), outfit.skin, 0.0, "skin"),
        Layer(figure.hair(body, sk, outfit.hair_length, outfit.hair_volume), outfit.hair, 0.06, "hair"),
    ]


def _shoulder_bag(outfit: Outfit, body: Body, sk: Skeleton) -> list[Layer]:
    """A bag hanging at the hip, slightly behind, on a strap over the shoulder."""
    lean = sk.phi["trunk"]
    up, ahead = upright(lean, sk.facing)
    s = body.stature
    centre = sk.joints["pelvis"] + 0.01 * s * up - 0.055 * s * ahead
    half_w, half_h = 0.075 * s, 0.06 * s
    corners = [(-1, -1), (1, -1), (1, 0.9), (0.85, 1), (-0.85, 1), (-1, 0.9)]
    box = np.array([centre + cx * half_w * ahead + cy * half_h * up for cx, cy in corners])
    top = centre + 0.9 * half_h * up
    shoulder = sk.joints["neck"] - 0.01 * s * up + 0.01 * s * ahead
    strap = limb(shoulder, top + 0.3 * half_w * ahead, 0.006 * s, 0.006 * s, sk.facing)
    colour = outfit.bag_colour
    return [Layer(strap, _shade(colour, 0.7), 0.0, "bag"), Layer(box, colour, outfit.texture, "bag")]


def _backpack(outfit: Outfit, body: Body, sk: Skeleton) -> list[Layer]:
    """A backpack against the upper back, its strap over the shoulder."""
    lean = sk.phi["trunk"]
    up, ahead = upright(lean, sk.facing)
    s, base = body.stature, sk.joints["pelvis"]
    back = 0.44 * body.chest
    # (level in trunk lengths, distance behind the back in tenths of stature)
    corners = [(0.40, -0.1), (1.0, -0.1), (1.03, 0.5), (0.97, 0.95), (0.48, 1.0), (0.38, 0.8)]
    box = np.array([base + u * body.trunk * up - (back + d * 0.1 * s) * ahead for u, d in corners])
    strap = limb(base + 0.98 * body.trunk * up, base + 0.6 * body.trunk * up + 0.3 * body.chest * ahead,
                 0.008 * s, 0.008 * s, sk.facing)
    return [Layer(box, outfit.bag_colour, outfit.texture, "bag"), Layer(strap, _shade(outfit.bag_colour, 0.7), 0.0, "bag")]


def dress(outfit: Outfit, body: Body, sk: Skeleton) -> list[Layer]:
    """The layers of one frame, in painting order: far arm, far leg, a far-side bag, trunk and
    head, near leg, skirt or coat, backpack, a near-side bag, near arm."""
    near = sk.near
    far = "l" if near == "r" else "r"
    layers = _arm(outfit, body, sk, far, outfit.far_shade) + _leg(outfit, body, sk, far, outfit.far_shade)
    bag = _shoulder_bag(outfit, body, sk) if outfit.bag == "shoulder" else []
    if not outfit.bag_near:
        layers += bag
    layers += _trunk(outfit, body, sk) + _leg(outfit, body, sk, near, 1.0)
    if outfit.lower == "skirt":
        layers.append(Layer(_drape(body, sk, outfit.skirt_hem, 0.006 * body.stature, 0.02 * body.stature),
                            outfit.lower_colour, outfit.texture, "skirt"))
    if outfit.coat is not None:
        coat = _drape(body, sk, outfit.coat_hem, 0.012 * body.stature, 0.012 * body.stature)
        layers.append(Layer(coat, outfit.coat, outfit.texture, "coat"))
        torso = figure.trunk_band(body, sk, _WAIST - 0.1, figure.TRUNK_TOP - 0.04, 0.012 * body.stature)
        layers.append(Layer(torso, outfit.coat, outfit.texture, "coat"))
    if outfit.bag == "backpack":
        layers += _backpack(outfit, body, sk)
    if outfit.bag_near:
        layers += bag
    return layers + _arm(outfit, body, sk, near, 1.0)
