"""Silhouettes and edges: the LMedS background, the extraction function, the threshold,
shadows, the walker's blob and the edge map, checked against slow references and ground truth."""

import os
from pathlib import Path

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import gaitrs
from gaitrs import InvalidInputError, synth
from gaitrs.background import background_from_frames, lmeds, sample_indices, sorting_network
from gaitrs.blobs import fill_holes, select_walker
from gaitrs.edges import edge_map
from gaitrs.extraction import EXTRACTION_TABLE, extraction, extraction_image, unchanged_range
from gaitrs.frames import open_frames
from gaitrs.halo import HaloTrim
from gaitrs.shadow import ShadowTest
from gaitrs.silhouette import SegmentConfig, Segmenter

NO_SHADOW_TESTS = SegmentConfig(shadow=None, faint_shadow=None)


def iou(a: np.ndarray, b: np.ndarray) -> float:
    a, b = a > 0, b > 0
    return float((a & b).sum() / (a | b).sum())


def shared_data() -> Path:
    default = Path(__file__).resolve().parents[1].parent / "shared" / "data"
    return Path(os.environ.get("GAITRS_SHARED_DATA", default))


# --- LMedS ---------------------------------------------------------------------------------


def median_of_squares(samples: np.ndarray, b: float) -> float:
    """The LMedS objective: the h-th smallest squared residual, h = n//2 + 1."""
    return float(np.sort((samples.astype(float) - b) ** 2)[len(samples) // 2])


@settings(max_examples=300, deadline=None)
@given(st.lists(st.lists(st.integers(0, 255), min_size=1, max_size=15), min_size=1, max_size=4).filter(
    lambda rows: len({len(r) for r in rows}) == 1))
def test_lmeds_is_the_brute_force_least_median_of_squares(pixels):
    samples = np.array(pixels, np.uint8).T  # n samples × pixels
    location = lmeds(samples)
    candidates = np.arange(0, 255.5, 0.5)  # integer samples: the optimum is a half-integer
    for pixel in range(samples.shape[1]):
        column = samples[:, pixel]
        objectives = np.array([median_of_squares(column, b) for b in candidates])
        assert median_of_squares(column, float(location[pixel])) == objectives.min()


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 80), st.integers(0, 2**32 - 1), st.sampled_from([2, 4, 256]))
def test_the_sorting_network_sorts_and_lmeds_of_uint8_is_that_of_a_sort_per_pixel(n, seed, levels):
    samples = np.random.default_rng(seed).integers(0, levels, (n, 64), dtype=np.uint8)  # few levels: ties
    ordered = samples.copy()
    for i, j in sorting_network(n):
        ordered[[i, j]] = np.sort(ordered[[i, j]], axis=0)
    assert np.array_equal(ordered, np.sort(samples, axis=0))
    assert np.array_equal(lmeds(samples), lmeds(samples.astype(np.int16)))  # the network, and a sort per pixel


def test_lmeds_ignores_a_walker_in_fewer_than_half_the_samples():
    rng = np.random.default_rng(0)
    wall = rng.normal(120, 2, (41, 50)).round()
    wall[:20] = 30  # the walker covers the pixel in 20 of 41 frames
    assert np.abs(lmeds(wall.astype(np.uint8)) - 120).max() <= 2.5
    with pytest.raises(InvalidInputError):
        lmeds(np.array([[1.0], [np.nan]]))


def test_samples_spread_over_the_whole_sequence():
    assert sample_indices(5, 41) == [0, 1, 2, 3, 4]
    picked = sample_indices(401, 41)
    assert len(picked) == 41 and picked[0] == 0 and picked[-1] == 400 and set(np.diff(picked)) == {10}


# --- the extraction function -----------------------------------------------------------------


def test_the_table_is_the_formula_and_zero_on_its_diagonal():
    a, b = np.meshgrid(np.arange(256), np.arange(256), indexing="ij")
    formula = 1 - (2 * np.sqrt((a + 1) * (b + 1)) / (a + b + 2)) * (2 * np.sqrt((256 - a) * (256 - b)) / (512 - a - b))
    np.testing.assert_allclose(EXTRACTION_TABLE, formula, atol=1e-7)
    assert np.all(np.diag(EXTRACTION_TABLE) == 0) and np.all(extraction(np.arange(256), np.arange(256)) < 1e-15)
    assert EXTRACTION_TABLE.min() >= 0 and EXTRACTION_TABLE.max() < 1
    np.testing.assert_array_equal(EXTRACTION_TABLE, EXTRACTION_TABLE.T)
    # relative: the same step of 10 counts more near black or white than at mid-grey
    assert extraction(10, 20) > extraction(120, 130) < extraction(240, 250)
    # f grows as a moves away from b, either way
    assert np.all(np.diff(EXTRACTION_TABLE[100:, 100]) > 0) and np.all(np.diff(EXTRACTION_TABLE[:101, 100]) < 0)


def test_colour_takes_the_largest_channel():
    rng = np.random.default_rng(1)
    image, background = rng.integers(0, 256, (2, 7, 9, 3), dtype=np.uint8)
    expected = extraction(image, background).max(axis=2)
    np.testing.assert_allclose(extraction_image(image, background), expected, atol=1e-6)


@pytest.mark.parametrize("threshold", [0.0, 1e-4, 2.4e-3, 0.05, 0.5])
def test_the_unchanged_range_is_exactly_where_f_stays_below_the_threshold(threshold):
    low, high = unchanged_range(threshold)
    a = np.arange(256)[:, None]
    inside = (a >= low[None, :]) & (a <= high[None, :])
    np.testing.assert_array_equal(inside, EXTRACTION_TABLE <= threshold)


# --- segmenting a synthetic walk ------------------------------------------------------------


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    """A synthetic walk written as mp4 (compression, noise, blur), 200 px tall at 384×288,
    segmented frame by frame."""
    files = synth.write_sequence(tmp_path_factory.mktemp("walk"), synth.Walker(stature=200), synth.Scene(), masks=True)
    source = open_frames(files.video)
    segmenter = Segmenter.from_source(source)
    results = []
    for frame in source:
        truth = cv2.imread(str(files.masks / f"{frame.index:06d}.png"), cv2.IMREAD_GRAYSCALE)
        results.append((frame.image, truth, segmenter.changed(frame.image), *segmenter(frame.image)))
    return segmenter, results


def test_the_silhouettes_match_the_truth(walk):
    """IoU ≥ 0.84 in every frame (measured 0.86–0.90); what is left is mostly the one-pixel
    halo the optical blur spreads around the walker."""
    _, results = walk
    scores = [iou(mask, truth) for _, truth, _, mask, _ in results]
    assert min(scores) >= 0.84, scores
    # the misses are few: the error is the halo outside, not the walker lost
    missed = [((truth > 0) & (mask == 0)).sum() / (truth > 0).sum() for _, truth, _, mask, _ in results]
    assert max(missed) < 0.03, missed


def test_the_automatic_threshold_separates_walker_and_noise(walk):
    """What the threshold module claims: before any cleaning, under 0.3 % false positives more
    than 2 px away from the walker, and under 0.1 % of the walker missed."""
    segmenter, results = walk
    false = far = missed = body = 0
    for _, truth, changed, _, _ in results:
        near = cv2.dilate(truth, np.ones((5, 5), np.uint8)) > 0
        false += ((changed > 0) & ~near).sum()
        far += (~near).sum()
        missed += ((changed == 0) & (truth > 0)).sum()
        body += (truth > 0).sum()
    assert false / far < 3e-3 and missed / body < 1e-3, (false / far, missed / body)
    assert 1e-3 < segmenter.threshold < 3e-3


def test_the_edges_outline_the_walker(walk):
    """The edges lie on the walker (99 % within 3 px of the truth: the blur's halo and the
    Sobel kernel's reach), and the true outline has an edge within 2 px almost everywhere."""
    _, results = walk
    ring = np.ones((5, 5), np.uint8)
    for _, truth, _, _, edges in results[::10]:
        astray = (edges > 0) & (cv2.dilate(truth, np.ones((7, 7), np.uint8)) == 0)
        assert astray.sum() <= 0.01 * (edges > 0).sum()
        outline = cv2.morphologyEx(truth, cv2.MORPH_GRADIENT, np.ones((3, 3), np.uint8)) > 0
        assert (cv2.dilate(edges, ring) > 0)[outline].mean() > 0.97


def shadowed_walk(darkening: float = 0.75):
    """A walk across the image with a cast shadow: the floor under and behind the feet
    darkened by ``darkening``, chromaticity unchanged; yields (image, true mask, shadow).
    The shadow covers a floor pixel in under a third of the frames, so it stays out of the
    LMedS background."""
    scene = synth.Scene(seed=3)
    for shot in synth.render_sequence(synth.Walker(stature=180), scene):
        rows = np.flatnonzero(shot.mask.any(axis=1))
        cols = np.flatnonzero(shot.mask[rows[-1] - 10 : rows[-1] + 1].any(axis=0))
        region = np.zeros(shot.mask.shape, np.uint8)
        centre = (int(cols.mean()) - 20, int(rows[-1]))
        cv2.ellipse(region, centre, (40, 8), 0, 0, 360, 255, -1)
        region[shot.mask > 0] = 0
        image = shot.image.astype(np.float32)
        image[region > 0] *= darkening
        yield np.clip(np.rint(image), 0, 255).astype(np.uint8), shot.mask, region


def test_a_cast_shadow_is_suppressed():
    """The shadow, an 80 × 16 px ellipse at the feet darkened to 75 % (the real indoor video's
    floor shadow darkens to 70–87 %), enters the silhouette
    almost entirely without the shadow tests and almost not at all with them."""
    shots = list(shadowed_walk())
    images = [image for image, _, _ in shots]
    kept = {}
    for name, config in (("with", SegmentConfig()), ("without", NO_SHADOW_TESTS)):
        segmenter = Segmenter.from_frames(images, config)
        masks = [segmenter(image)[0] for image in images]
        kept[name] = np.mean([((m > 0) & (r > 0)).sum() / (r > 0).sum() for m, (_, _, r) in zip(masks, shots)])
        kept[name + " iou"] = min(iou(m, t) for m, (_, t, _) in zip(masks, shots))
    # Measured: 99.99 % kept without the tests, 3.3 % with them (the rim the closing restores).
    assert kept["without"] > 0.95 and kept["with"] < 0.05, kept
    assert kept["with iou"] >= 0.9 and kept["without iou"] < 0.8, kept


def test_the_shadow_test_passes_darkening_and_refuses_colour():
    background = np.full((1, 4, 3), (90, 100, 110), np.uint8)
    image = np.array([[(68, 75, 83), (81, 90, 99), (35, 35, 40), (120, 70, 45)]], np.uint8)
    # 75 % shadow, 90 % shadow, black shoes (too dark), blue trousers (other chromaticity)
    np.testing.assert_array_equal(ShadowTest()(image, background)[0], [True, True, False, False])
    with pytest.raises(InvalidInputError):
        ShadowTest(ratio_min=0.9, ratio_max=0.5)


@pytest.mark.parametrize("test", [ShadowTest(), ShadowTest(0.85, 1.0, 0.01)])
def test_the_shadow_test_is_its_definition_in_floats(test):
    rng = np.random.default_rng(2)
    image = rng.integers(0, 256, (150, 150, 3), dtype=np.uint8)
    darkened = np.clip(image / rng.uniform(0.4, 1.05, (150, 150, 1)), 0, 255).astype(np.uint8)
    for background in (rng.integers(0, 256, image.shape, dtype=np.uint8), darkened):
        a, b = image.astype(float) + 1, background.astype(float) + 1
        ratio = a / b
        darker = np.all((ratio >= test.ratio_min) & (ratio <= test.ratio_max), axis=2)
        shift = np.abs(a / a.sum(2, keepdims=True) - b / b.sum(2, keepdims=True)).max(2)
        expected = darker & (shift <= test.chroma)
        assert expected.sum() > 0
        np.testing.assert_array_equal(test(image, background), expected)


def test_dark_shoes_on_a_textured_floor_are_not_taken_for_shadow():
    """The synthetic walker's near-black shoes darken the textured floor by 0.4–0.6: under 5 %
    of the feet's pixels may go missing (a lower ratio bound of 0.5 lost the toes)."""
    walker, scene = synth.Walker(stature=200, gait="cgm23"), synth.Scene(seed=1)
    shots = list(synth.render_sequence(walker, scene, frames=40))
    segmenter = Segmenter.from_frames([shot.image for shot in shots])
    model, camera = gaitrs.BodyModel(walker.stature), scene.camera()
    feet = [gaitrs.PART_NAMES.index(name) + 1 for name in ("foot_l", "foot_r")]
    missed, total = 0, 0
    for shot in shots:
        _, labels = gaitrs.render(model, shot.pose, camera, walker.direction)
        foot = np.isin(labels, feet)
        missed += int((foot & (segmenter(shot.image)[0] == 0)).sum())
        total += int(foot.sum())
    assert missed < 0.05 * total, (missed, total)


def blurred_bar(width: int, level: int, blur: float = 1.2) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A vertical bar ``width`` px wide of grey ``level`` on a wall of 215, blurred: (image,
    background, the bar's true mask, the mask of every pixel changed by more than 8 levels)."""
    truth = np.zeros((60, 60), np.uint8)
    truth[10:50, 30 - width // 2 : 30 - width // 2 + width] = 255
    sharp = np.where(truth[..., None] > 0, level, 215).astype(np.float32).repeat(3, axis=2)
    image = np.clip(np.rint(cv2.GaussianBlur(sharp, (0, 0), blur)), 0, 255).astype(np.uint8)
    background = np.full_like(image, 215)
    changed = np.where(np.abs(image.astype(int) - 215).max(axis=2) > 8, 255, 0).astype(np.uint8)
    return image, background, truth, changed


def test_the_halo_trim_puts_the_boundary_where_the_blend_is_half_walker():
    """A black bar blurred into a white wall (σ = 1.2 px): the pixels changed by 8 levels spread
    two pixels beyond each side; one round of the trim leaves one (its core, three pixels in,
    is itself a blend), a second takes the mask to the bar."""
    image, background, truth, changed = blurred_bar(12, 35)
    width = lambda mask: int((mask[30] > 0).sum())  # noqa: E731
    assert width(changed) == width(truth) + 4
    once, twice = HaloTrim()(changed, image, background), HaloTrim(rounds=2)(changed, image, background)
    assert width(once) == width(truth) + 2 and width(twice) == width(truth)
    assert not (once & ~changed).any() and iou(twice, truth) > 0.95  # only removes


def test_the_halo_trim_leaves_a_wide_blend_coloured_region_and_empty_masks_alone():
    """A grey bar (a blend of black and white by its colour alone, α ≈ 0.2) wider than the band:
    only its blurred rim is tested, against its own core's colour, and it stays whole."""
    image, background, truth, changed = blurred_bar(16, 175)
    trimmed = HaloTrim()(changed, image, background)
    assert iou(trimmed, truth) > 0.9
    empty = np.zeros_like(changed)
    assert not HaloTrim()(empty, image, background).any()
    with pytest.raises(InvalidInputError):
        HaloTrim(band=3.0, core=2.0)


def test_the_halo_trim_keeps_another_material_at_the_boundary():
    """A black trouser leg (25) on a floor of 80 with a light shoe (140) at its foot, two pixels
    thin, as on the real indoor video: the shoe's pixels are tested against the black leg's core
    colour, but they changed the other way from the floor, are no blend of the two and stay
    (before, 70 % of them were trimmed as halo)."""
    leg, shoe = np.zeros((60, 60), np.uint8), np.zeros((60, 60), np.uint8)
    leg[5:45, 24:36] = 255
    shoe[45:47, 16:36] = 255
    sharp = np.full((60, 60, 3), 80, np.float32)
    sharp[leg > 0], sharp[shoe > 0] = 25, 140
    image = np.clip(np.rint(cv2.GaussianBlur(sharp, (0, 0), 0.5)), 0, 255).astype(np.uint8)
    background = np.full_like(image, 80)
    changed = np.where(np.abs(image.astype(int) - 80).max(axis=2) > 8, 255, 0).astype(np.uint8)
    trimmed = HaloTrim()(changed, image, background)
    assert (trimmed[shoe > 0] > 0).mean() > 0.95
    assert iou(trimmed, np.maximum(leg, shoe)) > 0.95


def test_the_shadow_below_and_between_the_feet_goes_and_stays_out():
    """Two legs on a floor with a shadow 30 px below the feet (as the real indoor video's glossy
    floor reflects her) and between them, darkened to 80 %: the first band (20 % of a box
    stretched by the shadow) misses the shadow between the feet, the second round reaches it,
    and filling the walker's holes does not put it back."""
    background = np.full((240, 200, 3), 200, np.uint8)
    background[150:] = 80  # the floor
    image = background.copy()
    truth = np.zeros((240, 200), np.uint8)
    truth[20:120, 85:115] = 255  # the trunk
    truth[120:190, 80:92] = 255  # the legs
    truth[120:190, 108:120] = 255
    shadow = np.zeros_like(truth)
    shadow[170:220, 70:130] = 255
    shadow[truth > 0] = 0
    image[shadow > 0] = np.rint(0.8 * background[shadow > 0]).astype(np.uint8)
    image[truth > 0] = (40, 60, 120)
    config = SegmentConfig(halo=None, faint_shadow=None, shadow_band=0.2)
    mask, _ = Segmenter(background, 0.005, config)(image)
    assert ((mask > 0) & (shadow > 0)).sum() < 0.02 * (shadow > 0).sum()
    assert iou(mask, truth) > 0.97


def test_another_moving_thing_is_left_out_and_a_larger_one_does_not_capture_the_walker():
    shots = list(synth.render_sequence(synth.Walker(stature=150), synth.Scene(seed=4), frames=40))
    images = []
    for index, shot in enumerate(shots):
        image = shot.image.copy()
        if index < 20:  # a small box drifting down on the right, then a larger one crossing fast
            cv2.rectangle(image, (350, 20 + 3 * index), (370, 40 + 3 * index), (20, 200, 20), -1)
        else:
            cv2.rectangle(image, (380 - 12 * (index - 20), 10), (380 - 12 * (index - 20) + 80, 80), (20, 200, 20), -1)
        images.append(image)
    segmenter = Segmenter.from_frames(images)
    for index, (image, shot) in enumerate(zip(images, shots)):
        mask, _ = segmenter(image)
        assert iou(mask, shot.mask) > 0.85, index


# --- the pieces one by one ------------------------------------------------------------------


def test_the_walker_keeps_its_detached_pieces_and_small_holes():
    mask = np.zeros((100, 100), np.uint8)
    mask[30:90, 40:55] = 255  # body
    mask[15:26, 42:53] = 255  # head cut off at the neck
    mask[50:60, 90:99] = 255  # something else, beside the walker
    blob = select_walker(mask)
    assert blob.mask[20, 47] == 255 and blob.mask[55, 95] == 0
    assert blob.box == (40, 15, 15, 75)
    holed = blob.mask.copy()
    holed[40:43, 45:48] = 0  # 9 px hole
    holed[60:80, 42:53] = 0  # 220 px gap: too big to fill at 50 px
    filled = fill_holes(holed, 50)
    assert filled[41, 46] == 255 and filled[70, 47] == 0


def test_a_users_own_mask_gets_edges_and_silhouettes_get_their_outline():
    mask = np.zeros((40, 40), np.uint8)
    mask[10:30, 10:20] = 255
    outline = edge_map(mask)
    assert outline[10, 15] == outline[29, 15] == outline[20, 10] == 255 and outline[20, 15] == 0
    image = np.zeros((40, 40, 3), np.uint8)  # black clothes on a black-masked background
    image[10:20, 10:20] = 200  # a light shirt over dark trousers
    edges = edge_map(mask, image)
    assert edges[20, 15] == 255 and edges[25, 15] == 0  # the step inside, not the flat part
    assert (edges >= outline).all()
    assert not edge_map(np.zeros_like(mask), image).any()
    with pytest.raises(InvalidInputError):
        edge_map(mask.astype(bool))


def test_bad_frames_and_settings_raise():
    segmenter = Segmenter(np.full((10, 10, 3), 100, np.uint8), 0.01)
    with pytest.raises(InvalidInputError, match="frame must be"):
        segmenter(np.zeros((10, 11, 3), np.uint8))
    with pytest.raises(InvalidInputError):
        Segmenter(np.full((10, 10, 3), np.nan), 0.01)
    with pytest.raises(InvalidInputError):
        SegmentConfig(max_hole=2.0)
    with pytest.raises(InvalidInputError):
        background_from_frames([np.zeros((4, 4, 3), np.uint8), np.zeros((4, 5, 3), np.uint8)])
    assert not segmenter(np.full((10, 10, 3), 100, np.uint8))[0].any()


# --- the real indoor video --------------------------------------------------------------------


def test_the_real_indoor_video_gives_one_whole_walker():
    video = shared_data() / "video" / "sidewalk_indoor.mp4"
    if not video.exists():
        pytest.skip(f"real video not found at {video} (set GAITRS_SHARED_DATA)")
    source = open_frames(video)
    segmenter = Segmenter.from_source(source)
    heights = {}
    for frame in source:
        mask, edges = segmenter(frame.image)
        if frame.index in (60, 100, 140, 250, 300):
            rows = np.flatnonzero(mask.any(axis=1))
            heights[frame.index] = rows[-1] - rows[0] + 1
            assert cv2.connectedComponents(mask)[0] == 2, frame.index  # one blob
            assert edges.any()
        if frame.index == 390:  # she has left
            assert (mask > 0).sum() < 500
    assert all(360 <= h <= 400 for h in heights.values()), heights  # she is about 380 px tall


def test_the_shadow_tests_do_not_take_a_walker_dressed_in_the_walls_own_hue():
    # An orange wall; her coat the wall's hue a tenth darker (the faint-shadow test's ratios),
    # her trousers blue, her shadow on the floor below her feet the wall's hue at 0.8.
    wall = np.array([60, 120, 200], np.float64)  # BGR
    background = np.tile(wall, (160, 120, 1)).astype(np.uint8)
    frame = background.copy()
    frame[20:80, 50:70] = np.rint(wall * 0.9).astype(np.uint8)  # head and coat
    frame[80:140, 52:68] = (150, 60, 40)  # trousers
    frame[140:150, 40:90] = np.rint(wall * 0.8).astype(np.uint8)  # her shadow
    segmenter = Segmenter(background, 0.002)
    blob = select_walker(segmenter.clean(segmenter.changed(frame)))
    assert blob is not None and blob.box[1] == 20 and blob.box[1] + blob.box[3] == 150
    kept = segmenter.suppress_shadows(frame, blob)
    # her coat kept (the tests would take the top half of the blob: refused), her shadow too
    assert kept.box[1] == 20
    # without the coat, the shadow is taken: the blob then ends at her feet
    plain = frame.copy()
    plain[20:80, 50:70] = (40, 40, 40)
    blob = select_walker(segmenter.clean(segmenter.changed(plain)))
    assert segmenter.suppress_shadows(plain, blob).box[1:4:2] == (20, 120)
