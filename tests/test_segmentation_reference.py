"""The fast segmentation steps against the plain ones they replaced, kept here as references
(the first implementations, whole-frame numpy): the same pixels, boxes and centroids, exactly."""

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gaitrs.blobs import MIN_PIECE, PIECE_REACH, RIVAL, fill_holes, select_walker, walker_in_box
from gaitrs.edges import edge_map
from gaitrs._native import halo_blends, shadow_pixels
from gaitrs.errors import InvalidInputError
from gaitrs.halo import HaloTrim
from gaitrs.shadow import ShadowTest
from gaitrs.silhouette import SHADOW_ROUNDS, SHADOW_TOP, SegmentConfig, Segmenter


def reference_select_walker(mask, previous=None):
    left, top, width, height = cv2.boundingRect(mask)
    if width == 0:
        return None
    crop = mask[top : top + height, left : left + width]
    _, labels, stats, centroids = cv2.connectedComponentsWithStats(crop, connectivity=8)
    areas, centroids = stats[1:, cv2.CC_STAT_AREA], centroids[1:] + (left, top)
    main = int(np.argmax(areas))
    if previous is not None:
        rivals = np.flatnonzero(areas >= RIVAL * areas[main])
        main = int(rivals[np.argmin(np.hypot(*(centroids[rivals] - previous).T))])
    first = left + stats[1 + main, cv2.CC_STAT_LEFT]
    last = first + stats[1 + main, cv2.CC_STAT_WIDTH]
    reach = PIECE_REACH * stats[1 + main, cv2.CC_STAT_HEIGHT]
    high = top + stats[1 + main, cv2.CC_STAT_TOP] - reach
    low = top + stats[1 + main, cv2.CC_STAT_TOP] + stats[1 + main, cv2.CC_STAT_HEIGHT] + reach
    keep = (areas >= MIN_PIECE * areas[main]) & (areas < areas[main])
    keep &= (centroids[:, 0] >= first) & (centroids[:, 0] < last) & (centroids[:, 1] >= high) & (centroids[:, 1] < low)
    keep[main] = True
    chosen = np.flatnonzero(keep)
    walker = np.zeros(mask.shape, np.uint8)
    walker[top : top + height, left : left + width][np.isin(labels, chosen + 1)] = 255
    weights = areas[chosen]
    centroid = tuple(float(c) for c in (centroids[chosen] * weights[:, None]).sum(axis=0) / weights.sum())
    return walker, cv2.boundingRect(walker), centroid


def reference_fill_holes(mask, max_area):
    x, y, w, h = cv2.boundingRect(mask)
    if w == 0:
        return mask
    crop = np.pad(mask[y : y + h, x : x + w] == 0, 1, constant_values=True).astype(np.uint8)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(crop, connectivity=4)
    outside = labels[0, 0]
    holes = [i for i in range(1, count) if i != outside and stats[i, cv2.CC_STAT_AREA] <= max_area]
    if not holes:
        return mask
    filled = mask.copy()
    filled[y : y + h, x : x + w][np.isin(labels[1:-1, 1:-1], holes)] = 255
    return filled


def reference_edge_map(mask, image, threshold):
    cross = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
    edges = np.zeros_like(mask)
    x, y, w, h = cv2.boundingRect(mask)
    if w == 0:
        return edges
    x0, y0, x1, y1 = max(x - 1, 0), max(y - 1, 0), min(x + w + 1, mask.shape[1]), min(y + h + 1, mask.shape[0])
    inside = np.where(mask[y0:y1, x0:x1] > 0, 255, 0).astype(np.uint8)
    crop = cv2.subtract(inside, cv2.erode(inside, cross))
    grey = cv2.cvtColor(image[y0:y1, x0:x1], cv2.COLOR_BGR2GRAY)
    masked = cv2.bitwise_and(grey, inside)
    gradient = cv2.add(cv2.convertScaleAbs(cv2.Sobel(masked, cv2.CV_16S, 1, 0)),
                       cv2.convertScaleAbs(cv2.Sobel(masked, cv2.CV_16S, 0, 1)))
    edges[y0:y1, x0:x1] = cv2.bitwise_or(crop, np.where(gradient > threshold, 255, 0).astype(np.uint8))
    return edges


def reference_halo(trim, mask, image, background):
    """One round of :class:`HaloTrim` on the whole mask's box, every colour in float."""
    x, y, w, h = cv2.boundingRect(mask)
    if w == 0:
        return mask
    x0, y0 = max(x - 1, 0), max(y - 1, 0)
    x1, y1 = min(x + w + 1, mask.shape[1]), min(y + h + 1, mask.shape[0])
    inside = cv2.distanceTransform(np.where(mask[y0:y1, x0:x1] > 0, 1, 0).astype(np.uint8), cv2.DIST_L2, 5)
    core = inside >= trim.core
    if not core.any():
        return mask
    to_core, labels = cv2.distanceTransformWithLabels(
        np.where(core, 0, 1).astype(np.uint8), cv2.DIST_L2, 5, labelType=cv2.DIST_LABEL_PIXEL
    )
    ys, xs = np.nonzero((inside > 0) & (inside <= trim.band) & (to_core <= trim.reach))
    if ys.size == 0:
        return mask
    cy, cx = np.argwhere(core)[labels[ys, xs] - 1].T
    crop, back = image[y0:y1, x0:x1].astype(np.float32), background[y0:y1, x0:x1].astype(np.float32)
    change, walker = crop[ys, xs] - back[ys, xs], crop[cy, cx] - back[ys, xs]
    contrast = (walker * walker).sum(axis=1)
    blend = (change * walker).sum(axis=1) / np.maximum(contrast, 1e-6)
    drop = (contrast >= trim.min_contrast**2) & (-trim.alpha < blend) & (blend < trim.alpha)
    trimmed = mask.copy()
    trimmed[ys[drop] + y0, xs[drop] + x0] = 0
    return trimmed


def reference_suppress_shadows(segmenter, frame, blob):
    """:meth:`Segmenter.suppress_shadows` with every test on each round's whole band and box,
    a result whose top lies more than SHADOW_TOP of the blob's height below its top refused."""
    result = _reference_rounds(segmenter, frame, blob)
    if result is not None and result.box[1] - blob.box[1] > SHADOW_TOP * blob.box[3]:
        return blob
    return result


def _reference_rounds(segmenter, frame, blob):
    config = segmenter.config
    for _ in range(SHADOW_ROUNDS):
        x, y, w, h = blob.box
        crop = blob.mask[y : y + h, x : x + w].copy()
        shadow = np.zeros(crop.shape, bool)
        if config.faint_shadow is not None:
            shadow |= config.faint_shadow(frame[y : y + h, x : x + w], segmenter.background[y : y + h, x : x + w])
        top = int(round((1 - config.shadow_band) * h))
        if config.shadow is not None and top < h:
            shadow[top:] |= config.shadow(frame[y + top : y + h, x : x + w], segmenter.background[y + top : y + h, x : x + w])
        shadow &= crop > 0
        if not shadow.any():
            return blob
        crop[shadow] = 0
        crop = cv2.morphologyEx(crop, cv2.MORPH_OPEN, np.ones((config.open_size,) * 2, np.uint8))
        if not crop.any():
            return None
        full = np.zeros(blob.mask.shape, np.uint8)
        full[y : y + h, x : x + w] = crop
        suppressed = walker_in_box(full, cv2.boundingRect(full), blob.centroid)
        if suppressed.box == blob.box:
            return suppressed
        blob = suppressed
    return blob


@st.composite
def masks(draw):
    """Binary masks of blobs, specks and holes, up to 64 × 64."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    height, width = draw(st.integers(1, 64)), draw(st.integers(1, 64))
    mask = np.zeros((height, width), np.uint8)
    for _ in range(draw(st.integers(0, 6))):
        x, y = rng.integers(0, width), rng.integers(0, height)
        mask[y : y + rng.integers(1, 30), x : x + rng.integers(1, 20)] = 255
    mask[rng.random(mask.shape) < draw(st.sampled_from([0.0, 0.02, 0.3]))] ^= 255
    return mask


@settings(max_examples=400, deadline=None)
@given(masks(), st.one_of(st.none(), st.tuples(st.floats(-10, 80), st.floats(-10, 80))))
def test_select_walker_is_the_reference(mask, previous):
    blob, expected = select_walker(mask, previous), reference_select_walker(mask, previous)
    assert (blob is None) == (expected is None)
    if blob is not None:
        np.testing.assert_array_equal(blob.mask, expected[0])
        assert blob.box == expected[1] and blob.centroid == expected[2]


@settings(max_examples=400, deadline=None)
@given(masks(), st.sampled_from([0.0, 1.0, 4.0, 30.0, 1e9, float("nan")]))
def test_fill_holes_is_the_reference(mask, max_area):
    np.testing.assert_array_equal(fill_holes(mask, max_area), reference_fill_holes(mask, max_area))


@settings(max_examples=300, deadline=None)
@given(masks(), st.integers(0, 2**32 - 1), st.sampled_from([0, 12.5, 48, 254.5, 255, 1e12]))
def test_edge_map_is_the_reference(mask, seed, threshold):
    image = np.random.default_rng(seed).integers(0, 256, (*mask.shape, 3), dtype=np.uint8)
    image = cv2.GaussianBlur(image, (3, 3), 0)
    np.testing.assert_array_equal(edge_map(mask, image, threshold), reference_edge_map(mask, image, threshold))


@settings(max_examples=200, deadline=None)
@given(masks(), st.integers(0, 5), st.integers(0, 5))
def test_the_cleaning_is_an_opening_then_a_closing(mask, open_size, close_size):
    segmenter = Segmenter(np.zeros((*mask.shape, 3), np.uint8), 0.01, SegmentConfig(open_size=open_size, close_size=close_size))
    expected = mask
    if open_size > 1:
        expected = cv2.morphologyEx(expected, cv2.MORPH_OPEN, np.ones((open_size, open_size), np.uint8))
    if close_size > 1:
        expected = cv2.morphologyEx(expected, cv2.MORPH_CLOSE, np.ones((close_size, close_size), np.uint8))
    np.testing.assert_array_equal(segmenter.clean(mask), expected)


@st.composite
def scenes(draw):
    """A blurred frame of a few coloured boxes on a textured background, the background and a
    mask of what changed: the halo's and the shadow's tests get blends, cores and shadows."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    height, width = draw(st.integers(2, 64)), draw(st.integers(2, 64))
    background = cv2.GaussianBlur(rng.integers(60, 230, (height, width, 3), dtype=np.uint8), (5, 5), 0)
    image = background.copy()
    for _ in range(draw(st.integers(1, 5))):
        x, y = rng.integers(0, width), rng.integers(0, height)
        box = (slice(y, y + rng.integers(1, 40)), slice(x, x + rng.integers(1, 25)))
        image[box] = rng.integers(0, 256, 3) if rng.random() < 0.6 else image[box] * rng.uniform(0.6, 0.95)
    image = cv2.GaussianBlur(image, (3, 3), 0)
    changed = np.where(np.abs(image.astype(int) - background).max(axis=2) > 8, 255, 0).astype(np.uint8)
    return image, background, changed


@settings(max_examples=300, deadline=None)
@given(scenes(), st.sampled_from([HaloTrim(), HaloTrim(band=1.0, core=2.0, reach=3.0, alpha=0.3, min_contrast=0.0)]),
       st.booleans())
def test_the_halo_trim_is_the_reference(scene, trim, boxed):
    image, background, changed = scene
    box = cv2.boundingRect(changed) if boxed else None
    np.testing.assert_array_equal(trim(changed, image, background, box), reference_halo(trim, changed, image, background))


@settings(max_examples=300, deadline=None)
@given(scenes(), st.sampled_from([0.0, 0.3, 0.6, 1.0]), st.booleans())
def test_the_shadow_rounds_are_the_reference(scene, band, faint):
    image, background, changed = scene
    config = SegmentConfig(shadow_band=band, faint_shadow=SegmentConfig().faint_shadow if faint else None)
    segmenter = Segmenter(background, 0.01, config)
    blob = select_walker(changed)
    if blob is None:
        return
    got, expected = segmenter.suppress_shadows(image, blob), reference_suppress_shadows(segmenter, image, blob)
    assert (got is None) == (expected is None)
    if got is not None:
        np.testing.assert_array_equal(got.mask, expected.mask)
        assert got.box == expected.box and got.centroid == expected.centroid


def test_the_native_halo_test_refuses_maps_that_do_not_fit():
    inside = np.zeros((4, 5), np.float32)
    inside[1:3, 1:4] = (1, 2, 1)
    inside[2, 2] = 3  # the one core pixel
    labels = np.ones((4, 5), np.int32)
    image = np.zeros((4, 5, 3), np.uint8)
    settings = (2.0, 3.0, 5.0, 0.5, 0.0)
    rows, columns = halo_blends(inside, inside, labels, image, image, settings)
    assert rows.dtype == np.intp and rows.size == columns.size
    for args in ((inside, inside[:3], labels, image, image), (inside, inside, labels, image[..., :2], image),
                 (inside, inside, labels + 1, image, image), (inside, inside, labels - 1, image, image)):
        with pytest.raises(InvalidInputError):
            halo_blends(*args, settings)
    with pytest.raises(TypeError):
        halo_blends(inside.astype(np.float64), inside, labels, image, image, settings)


def test_the_native_shadow_test_refuses_crops_that_do_not_fit():
    image = np.full((4, 5, 3), 100, np.uint8)
    low, high = ShadowTest().ratio_bounds(image)
    mask = np.full((4, 5), 255, np.uint8)
    rows, columns = shadow_pixels((image * 0.8).astype(np.uint8), (low, high), image, mask, 0.03)
    assert rows.dtype == np.intp and rows.size == columns.size == 20
    for args in ((image[:3], (low, high), image, mask), (image, (low[:, :4], high), image, mask),
                 (image, (low, high), image, mask[:, :4]), (image[..., :2], (low[..., :2], high[..., :2]), image[..., :2], mask)):
        with pytest.raises(InvalidInputError):
            shadow_pixels(*args, 0.03)
