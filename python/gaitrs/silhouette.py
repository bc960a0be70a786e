"""From a frame to what the tracker sees: the walker's silhouette and its edges (method.md §3).

A :class:`Segmenter` holds the LMedS background (:mod:`gaitrs.background`) and the threshold
on the extraction function (:mod:`gaitrs.extraction`, :mod:`gaitrs.threshold`); called on a
frame it returns ``(mask, edges)``, uint8 ``H × W`` each, 255 on the walker and on edges, as
:meth:`gaitrs.Tracker.step` takes them. The steps, each its own method, are:

0. the frame matched to the background's light (:mod:`gaitrs.light`: a sudden change of it);
1. :meth:`Segmenter.changed`: pixels where ``f(a, b) > T`` in some channel;
2. :meth:`Segmenter.clean`: morphological opening (outliers) then closing (small gaps);
3. :meth:`Segmenter.select`: the walker's blob (:mod:`gaitrs.blobs`);
   :meth:`Segmenter.join_weak`: with the regions beside it changed by less than ``T`` but by
   many times their own noise (:mod:`gaitrs.hysteresis`);
4. :meth:`Segmenter.suppress_shadows`: shadow pixels (:mod:`gaitrs.shadow`) removed near its feet;
5. :meth:`Segmenter.fill`: its small holes filled (not the shadow removed);
6. :meth:`Segmenter.trim_halo`: the boundary's blend pixels removed (:mod:`gaitrs.halo`);
7. :func:`gaitrs.edges.edge_map`: Sobel edges of the masked frame.

Any step can be replaced: call the others yourself, or pass your own mask to ``edge_map``.
The segmenter remembers where the walker was (for step 3); :meth:`Segmenter.reset` forgets.

>>> from gaitrs import synth
>>> shots = list(synth.render_sequence(synth.Walker(stature=150), synth.Scene(), frames=30))
>>> segmenter = Segmenter.from_frames([shot.image for shot in shots])
>>> mask, edges = segmenter(shots[10].image)
>>> truth = shots[10].mask > 0
>>> bool(((mask > 0) & truth).sum() / ((mask > 0) | truth).sum() > 0.8)
True
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np

from gaitrs.background import DEFAULT_SAMPLES, background_and_noise, sample_frames
from gaitrs.blobs import Blob, Trail, fill_holes, select_walker, walker_in_box, walker_in_crop
from gaitrs.edges import EDGE_THRESHOLD, edge_map
from gaitrs._native import shadow_pixels
from gaitrs._numbers import real
from gaitrs.errors import InvalidInputError
from gaitrs.extraction import unchanged_range
from gaitrs.frames import FrameSource
from gaitrs.halo import HaloTrim
from gaitrs.hysteresis import WeakChanges
from gaitrs.light import match_light, match_samples
from gaitrs.shadow import ShadowTest
from gaitrs.threshold import MAX_NOISE_MULTIPLE, NOISE_MULTIPLE, automatic_threshold

__all__ = ["MAX_KERNEL", "SegmentConfig", "Segmenter"]

MAX_KERNEL = 255
"""The largest opening or closing kernel, pixels: wider than any walker's limb by far."""


@dataclass(frozen=True)
class SegmentConfig:
    """The segmenter's settings.

    Attributes:
        noise_multiple: for the automatic threshold (:mod:`gaitrs.threshold`).
        open_size, close_size: square kernels of the opening and the closing, pixels (0: skip).
        max_hole: the largest hole filled, as a fraction of the walker's area.
        weak: the weak changes joined to the walker's blob (e.g. ``WeakChanges()``), ``None``
            to join none, as when the segmenter is given no noise. **Decision:** ``None`` by
            default: on the foreign walks they mend the low-contrast ones (legs 7.3 / 7.4° →
            6.7 / 6.7° from video), but on the real indoor clip a few tens of pixels they add
            to her mask in frames 265–311 take the backward pass's hips out of rhythm
            (tests/test_track_cli.py; docs/segmentation.md).
        shadow: the shadow test near the feet, ``None`` to keep shadows there.
        shadow_band: that test applies to the lowest this fraction of the walker's height.
            **Decision:** 0.3, below the knee (0.28 of the stature): on the real indoor video
            the shadow between her feet reaches up the black skirting board, 0.22 of her height
            above her soles; on benchmarks/track_accuracy.py's 12 walkers the segmented masks
            differ from 0.2's in 103 of 459 000 pixels.
        faint_shadow: the test for faint shadows, anywhere on the walker (a soft shadow on
            the wall behind, as in the real indoor video), ``None`` to keep them.
        halo: the test of the boundary's blend pixels, ``None`` to keep them.
        edge_threshold: the Sobel gradient counted as edge.

    Raises :class:`gaitrs.InvalidInputError` for a setting out of its range (NaN included).
    """

    noise_multiple: float = NOISE_MULTIPLE
    open_size: int = 3
    close_size: int = 3
    max_hole: float = 0.02
    weak: WeakChanges | None = None
    shadow: ShadowTest | None = field(default_factory=ShadowTest)
    shadow_band: float = 0.3
    faint_shadow: ShadowTest | None = field(default_factory=lambda: ShadowTest(0.85, 1.0, 0.01))
    halo: HaloTrim | None = field(default_factory=HaloTrim)
    edge_threshold: float = EDGE_THRESHOLD

    def __post_init__(self) -> None:
        sizes = (self.open_size, self.close_size)
        if not all(isinstance(size, (int, np.integer)) and 0 <= size <= MAX_KERNEL for size in sizes):
            raise InvalidInputError(f"open_size and close_size must be whole numbers of pixels, 0 to {MAX_KERNEL}; got {sizes}")
        if not (0 <= real(self.max_hole) <= 1 and 0 <= real(self.shadow_band) <= 1):
            raise InvalidInputError(f"max_hole and shadow_band must lie in [0, 1]; got {self.max_hole}, {self.shadow_band}")
        if not (0 < real(self.noise_multiple) <= MAX_NOISE_MULTIPLE):
            raise InvalidInputError(f"noise_multiple must lie in (0, {MAX_NOISE_MULTIPLE:g}]; got {self.noise_multiple}")
        if not (0 <= real(self.edge_threshold) < math.inf):
            raise InvalidInputError(f"edge_threshold must be a finite number >= 0; got {self.edge_threshold}")


SHADOW_ROUNDS = 3
"""At most this many rounds of the shadow test (:meth:`Segmenter.suppress_shadows`)."""

SHADOW_TOP = 0.1
"""The most of a blob's height, from its top, that the shadow tests may take
(:meth:`Segmenter.suppress_shadows`): a shadow lies below and beside the walker, never over her
head, so tests that took more of the top took the walker. Clothes a little darker than the
wall behind and of its own hue pass the faint-shadow test: on the foreign walks
(docs/segmentation.md) walk 21's mask IoU median 0.25 with the tests as they were, 0.39 with this bound, every other
walk's as before (0.2 the same), the 5th percentile over all 0.490 → 0.561."""


def _kernel(size: int) -> np.ndarray | None:
    return np.ones((size, size), np.uint8) if size > 1 else None


class Segmenter:
    """Silhouette and edges of a walker against a fixed background.

    Args:
        background: the background, uint8 or float ``H × W × 3`` BGR (rounded to grey levels,
            clipped to 0 … 255), at least 1 × 1.
        threshold: ``T`` on the extraction function ``f``, a number ≥ 0.
        config: the other settings.
        noise: each pixel-channel's noise about the background, float ``H × W × 3`` (the LMedS
            scale, :func:`gaitrs.background.background_and_noise`), for the weak changes;
            ``None``: none are joined.

    Raises :class:`gaitrs.InvalidInputError` for a background of another shape, dtype (not a
    real number) or with NaN or infinity, and for a NaN or negative threshold; calling it on a
    frame other than uint8 of the background's shape raises it too.
    """

    def __init__(self, background: np.ndarray, threshold: float, config: SegmentConfig = SegmentConfig(),
                 noise: np.ndarray | None = None) -> None:
        background = np.asarray(background)
        numeric = np.issubdtype(background.dtype, np.integer) or np.issubdtype(background.dtype, np.floating)
        if not (numeric and background.ndim == 3 and background.shape[2] == 3 and background.size
                and np.all(np.isfinite(background))):
            raise InvalidInputError(
                f"the background must be a finite, non-empty H×W×3 BGR image; got {background.dtype} {background.shape}"
            )
        threshold = real(threshold)
        self.background = np.clip(np.rint(background), 0, 255).astype(np.uint8)
        self.threshold, self.config = threshold, config
        low, high = unchanged_range(threshold)
        self._low, self._high = low[self.background], high[self.background]
        self._open, self._close = _kernel(config.open_size), _kernel(config.close_size)
        self._dilation = _kernel(config.open_size + config.close_size - 1)
        self._weak = None if noise is None or config.weak is None else config.weak.ranges(self.background, np.asarray(noise))
        self._shadow_bounds = {test: test.ratio_bounds(self.background) for test in (config.shadow, config.faint_shadow) if test is not None}
        self._previous: tuple[float, float] | None = None
        self._trail = Trail()

    @classmethod
    def from_frames(cls, images: Sequence[np.ndarray], config: SegmentConfig = SegmentConfig()) -> Segmenter:
        """A segmenter whose background and automatic threshold come from ``images`` (uint8
        BGR, spread over the sequence), matched to one light (:func:`gaitrs.light.match_samples`)."""
        images = match_samples(images)
        background, noise = background_and_noise(images)
        levels = np.clip(np.rint(background), 0, 255).astype(np.uint8)
        return cls(levels, automatic_threshold(images, levels, config.noise_multiple), config, noise)

    @classmethod
    def from_source(cls, source: FrameSource, samples: int = DEFAULT_SAMPLES, config: SegmentConfig = SegmentConfig()) -> Segmenter:
        """:meth:`from_frames` on ``samples`` frames spread over ``source``'s range."""
        return cls.from_frames(sample_frames(source, samples), config)

    def reset(self) -> None:
        """Forget where the walker was (a new sequence)."""
        self._previous, self._trail = None, Trail()

    def _check(self, frame: np.ndarray) -> None:
        if not isinstance(frame, np.ndarray) or frame.shape != self.background.shape or frame.dtype != np.uint8:
            got = f"{frame.dtype} {frame.shape}" if isinstance(frame, np.ndarray) else type(frame).__name__
            raise InvalidInputError(f"frame must be a uint8 numpy array {self.background.shape}; got {got}")

    def changed(self, frame: np.ndarray) -> np.ndarray:
        """Step 1: uint8 ``H × W``, 255 where ``f(a, b) > T`` in some channel."""
        self._check(frame)
        return cv2.bitwise_not(cv2.inRange(frame, self._low, self._high))

    def clean(self, changed: np.ndarray) -> np.ndarray:
        """Step 2: opening then closing (erode, dilate, dilate, erode: for odd kernels the two
        dilations by squares as one by the square of their summed reach, the same pixels at a
        quarter less)."""
        if self._open is not None and self._close is not None and len(self._open) % 2 and len(self._close) % 2:
            return cv2.erode(cv2.dilate(cv2.erode(changed, self._open), self._dilation), self._close)
        if self._open is not None:
            changed = cv2.morphologyEx(changed, cv2.MORPH_OPEN, self._open)
        if self._close is not None:
            changed = cv2.morphologyEx(changed, cv2.MORPH_CLOSE, self._close)
        return changed

    def select(self, cleaned: np.ndarray) -> Blob | None:
        """Step 3: the walker's blob (``None`` when nothing changed), chosen by where her trail
        (:class:`gaitrs.blobs.Trail`) expects her and her usual size; remembers it."""
        blob = select_walker(cleaned, self._trail.expected(), self._trail.size())
        self._trail.add(blob)
        if blob is not None:
            self._previous = blob.centroid
        return blob

    def join_weak(self, frame: np.ndarray, blob: Blob) -> Blob:
        """Step 3, continued: the blob with the regions of weak changes that join it
        (:meth:`gaitrs.hysteresis.WeakChanges.join`); the blob itself without the noise."""
        if self._weak is None:
            return blob
        return self.config.weak.join(blob, frame, self._weak)

    def _shadow(self, test: ShadowTest, frame: np.ndarray, blob: Blob, rows: slice, cols: slice) -> tuple[np.ndarray, np.ndarray]:
        """Rows and columns, from ``(rows.start, cols.start)``, of the blob's pixels in
        ``[rows, cols]`` that ``test`` calls shadow (one pass in Rust,
        :func:`gaitrs._native.shadow_pixels`, the test's arithmetic)."""
        low, high = self._shadow_bounds[test]
        return shadow_pixels(frame[rows, cols], (low[rows, cols], high[rows, cols]), self.background[rows, cols],
                             blob.mask[rows, cols], test.chroma)

    def suppress_shadows(self, frame: np.ndarray, blob: Blob) -> Blob | None:
        """Step 4: the blob without its shadow pixels (the ``shadow`` test in the lowest
        ``shadow_band`` of its height, the ``faint_shadow`` test anywhere), opened again and
        selected anew; ``None`` if nothing is left. Only the blob's box is looked at. Repeated
        while the blob's box shrinks, up to :data:`SHADOW_ROUNDS` times: a shadow or floor
        reflection below the feet makes the first box too tall, and its band too low to reach
        the shadow between the feet. A round after the first tests only the rows of its band
        that no round has: the blob it starts from lies within the last one's, whose shadow
        pixels are gone, so a pixel tested again would pass as before. A result whose top lies
        more than :data:`SHADOW_TOP` of the blob's height below the blob's is refused: the blob
        is kept as it came."""
        tested, original = None, blob
        for _ in range(SHADOW_ROUNDS):
            suppressed, tested = self._suppress_once(frame, blob, tested)
            if suppressed is None or suppressed.box == blob.box:
                break
            blob = suppressed
        if suppressed is not None and suppressed.box[1] - original.box[1] > SHADOW_TOP * original.box[3]:
            return original  # the tests took the top of her: they took her, not a shadow
        return suppressed

    def _suppress_once(self, frame: np.ndarray, blob: Blob, tested: int | None) -> tuple[Blob | None, int]:
        """One round of :meth:`suppress_shadows`, after rounds whose band tests looked from
        row ``tested`` down (``None``: the first); the blob left and the row its band tests
        have now looked from."""
        x, y, w, h = blob.box
        cols = slice(x, x + w)
        found = []
        if self.config.faint_shadow is not None and tested is None:
            found.append((0, self._shadow(self.config.faint_shadow, frame, blob, slice(y, y + h), cols)))
        top = int(round((1 - self.config.shadow_band) * h))
        untested = y + h if tested is None else min(y + h, tested)
        if self.config.shadow is not None and y + top < untested:
            found.append((top, self._shadow(self.config.shadow, frame, blob, slice(y + top, untested), cols)))
        tested = y + top if tested is None else min(tested, y + top)
        if not any(ys.size for _, (ys, _) in found):
            return blob, tested
        crop = blob.mask[y : y + h, cols].copy()
        for offset, (ys, xs) in found:
            crop[ys + offset, xs] = 0
        if self._open is not None:
            crop = cv2.morphologyEx(crop, cv2.MORPH_OPEN, self._open)
        left, upper, width, height = cv2.boundingRect(crop)
        if width == 0:
            return None, tested
        kept = crop[upper : upper + height, left : left + width]
        return walker_in_crop(kept, (x + left, y + upper), blob.mask.shape, blob.centroid), tested

    def fill(self, blob: Blob) -> np.ndarray:
        """Step 5: the blob's mask with its holes up to ``max_hole`` of its area filled."""
        x, y, w, h = blob.box
        area = cv2.countNonZero(blob.mask[y : y + h, x : x + w])
        return fill_holes(blob.mask, self.config.max_hole * float(area), blob.box)

    def trim_halo(self, frame: np.ndarray, mask: np.ndarray, box: tuple[int, int, int, int]
                  ) -> tuple[np.ndarray, tuple[int, int, int, int]]:
        """Step 6: ``mask`` (its bounding box ``box``, exactly) without the boundary's blend pixels
        (``halo``), the walker's blob selected again; the mask and its box (all 0 and an empty
        box if nothing is left)."""
        if self.config.halo is None:
            return mask, box
        trimmed = self.config.halo(mask, frame, self.background, box)
        if trimmed is mask:
            return mask, box
        x, y, w, h = box
        left, top, width, height = cv2.boundingRect(trimmed[y : y + h, x : x + w])  # it only removes
        if width == 0:
            return np.zeros_like(mask), (0, 0, 0, 0)
        blob = walker_in_box(trimmed, (x + left, y + top, width, height), self._previous)
        return blob.mask, blob.box

    def silhouette(self, frame: np.ndarray) -> np.ndarray:
        """Steps 1–6: the walker's mask, uint8 ``H × W``, 255 on the walker (all 0 if none).
        The hole filling does not put back what the shadow test removed (the floor between
        the feet, enclosed by the legs and the shadow's rest, is such a hole)."""
        return self._silhouette(frame)[0]

    def _silhouette(self, frame: np.ndarray) -> tuple[np.ndarray, tuple[int, int, int, int]]:
        """:meth:`silhouette` and its bounding box (filling holes keeps the blob's)."""
        empty = (np.zeros(frame.shape[:2], np.uint8), (0, 0, 0, 0))
        blob = self.select(self.clean(self.changed(frame)))
        if blob is None:
            return empty
        blob = self.join_weak(frame, blob)
        suppressed = self.suppress_shadows(frame, blob)
        if suppressed is None:
            return empty
        mask = self.fill(suppressed)
        if suppressed is not blob:
            x, y, w, h = blob.box
            rows, cols = slice(y, y + h), slice(x, x + w)
            removed = cv2.subtract(blob.mask[rows, cols], suppressed.mask[rows, cols])  # 255 or 0 each
            cv2.subtract(mask[rows, cols], removed, dst=mask[rows, cols])
        return self.trim_halo(frame, mask, suppressed.box)

    def __call__(self, frame: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(mask, edges)`` of one BGR uint8 frame, matched to the background's light first
        (step 0)."""
        self._check(frame)
        frame = match_light(frame, self.background)
        mask, box = self._silhouette(frame)
        return mask, edge_map(mask, frame, self.config.edge_threshold, box)
