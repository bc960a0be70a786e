"""Smooth random texture for synthetic scenes and cloth (:mod:`gaitrs.synth`, :mod:`gaitrs.foreign`)."""

from __future__ import annotations

import cv2
import numpy as np

__all__ = ["fractal_noise"]


def fractal_noise(rng: np.random.Generator, height: int, width: int,
                  octaves: tuple[tuple[int, float], ...]) -> np.ndarray:
    """A ``height × width`` float32 texture in about [-1, 1]: for each ``(cell, weight)`` of
    ``octaves``, normal noise on a grid of ``cell``-pixel cells, cubic-interpolated up and
    weighted (coarse scales with the larger weights make it smooth)."""
    texture = np.zeros((height, width), np.float32)
    for cell, weight in octaves:
        coarse = rng.standard_normal((height // cell + 2, width // cell + 2)).astype(np.float32)
        texture += weight * cv2.resize(coarse, (width, height), interpolation=cv2.INTER_CUBIC)
    return texture
