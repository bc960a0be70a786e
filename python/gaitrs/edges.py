"""The edge map the tracker matches the model's outline to: Sobel edges of the masked image.

As in the paper (Sec. 6.2) the frame is masked by the silhouette and the Sobel operator applied
to it, which finds the edges inside the walker too (a near leg over the far one, an arm over
the torso). **Decision:** the silhouette's own boundary always counts as edge as well: for a
walker dressed as dark as the masked-out background (the real indoor video's black clothes),
the masked image has next to no step there.
"""

from __future__ import annotations

import cv2
import numpy as np

from gaitrs._numbers import real
from gaitrs.errors import InvalidInputError

__all__ = ["EDGE_THRESHOLD", "edge_map"]

EDGE_THRESHOLD = 48
"""Sobel gradient ``|gx| + |gy|`` counted as edge: a step of 12 grey levels (the 3 × 3
kernel's gain is 4), three times what σ = 3 sensor noise gives on average."""

_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))


def _describe(value: object) -> str:
    return f"{value.dtype} {value.shape}" if isinstance(value, np.ndarray) else type(value).__name__


def edge_map(mask: np.ndarray, image: np.ndarray | None = None, threshold: float = EDGE_THRESHOLD,
             box: tuple[int, int, int, int] | None = None) -> np.ndarray:
    """The edges of the walker: uint8 ``H × W``, 255 on an edge pixel.

    Args:
        mask: the silhouette, uint8 ``H × W``, nonzero on the walker.
        image: the frame (uint8 ``H × W`` grey or ``H × W × 3`` BGR); ``None`` (ready-made
            silhouettes) gives the silhouette's boundary alone.
        threshold: the Sobel gradient that counts as edge, a number ≥ 0.
        box: the silhouette's bounding box (``cv2.boundingRect(mask)``), found here if ``None``.

    Raises:
        InvalidInputError: a mask or image of another type, dtype, shape or channel count, or
            a threshold that is NaN or negative.
    """
    if not isinstance(mask, np.ndarray) or mask.ndim != 2 or mask.dtype != np.uint8:
        raise InvalidInputError(f"mask must be a uint8 H×W numpy array; got {_describe(mask)}")
    if image is not None and not (
        isinstance(image, np.ndarray) and image.dtype == np.uint8 and image.shape[:2] == mask.shape
        and (image.ndim == 2 or (image.ndim == 3 and image.shape[2] in (3, 4)))
    ):
        raise InvalidInputError(f"image must be uint8 grey or BGR(A) of the mask's size {mask.shape}; got {_describe(image)}")
    threshold = real(threshold)
    if not threshold >= 0:  # also refuses NaN
        raise InvalidInputError(f"the edge threshold must be a number >= 0; got {threshold}")
    edges = np.zeros(mask.shape, np.uint8)  # C order, as the crops OpenCV writes into need
    x, y, w, h = cv2.boundingRect(mask) if box is None else box
    if w == 0:
        return edges
    x0, y0, x1, y1 = max(x - 1, 0), max(y - 1, 0), min(x + w + 1, mask.shape[1]), min(y + h + 1, mask.shape[0])
    inside = cv2.threshold(mask[y0:y1, x0:x1], 0, 255, cv2.THRESH_BINARY)[1]  # 255 where > 0
    crop = edges[y0:y1, x0:x1]
    cv2.subtract(inside, cv2.erode(inside, _CROSS), dst=crop)
    if image is not None:
        grey = image[y0:y1, x0:x1]
        grey = cv2.cvtColor(grey, cv2.COLOR_BGR2GRAY) if grey.ndim == 3 else grey
        masked = cv2.bitwise_and(grey, inside)
        gradient = cv2.add(
            cv2.convertScaleAbs(cv2.Sobel(masked, cv2.CV_16S, 1, 0)),
            cv2.convertScaleAbs(cv2.Sobel(masked, cv2.CV_16S, 0, 1)),
        )
        # gradient > threshold: OpenCV compares 8-bit pixels with the threshold's floor, the same
        # for whole-number pixels; past 255 nothing counts, as the floor must stay in range
        steps = cv2.threshold(gradient, min(threshold, 255.0), 255, cv2.THRESH_BINARY)[1]
        cv2.bitwise_or(crop, steps, dst=crop)
    return edges
