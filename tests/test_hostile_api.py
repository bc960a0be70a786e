"""Hostile input to every public Python entry point, by property-based tests.

Each call gets arrays of random shape, dtype, layout and content (empty, 1 × 1, non-contiguous,
negative strides, all 0, all 255, NaN and infinity in floats) or numbers at and past their bounds
(NaN, ±inf, negative, huge, integers beyond 64 bits). Each either works, and what it returns holds
only finite numbers of the documented kind, or raises a documented exception: ``InvalidInputError``
(a ``ValueError``) for a bad value, ``TypeError`` for an argument of the wrong Python type. Nothing
else gets out: no ``PanicException``, no numpy or OpenCV error, no NaN in a ``Pose``.

The searches are small (``max_examples`` a few dozen); ``HYPOTHESIS_PROFILE=soak`` (``.ci/soak``)
runs each a hundred times longer.
"""

import math
import os
import pickle

import cv2
import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import gaitrs
from gaitrs import (
    BodyModel,
    Camera,
    InternalError,
    InvalidInputError,
    Observation,
    PefConfig,
    Pose,
    SegmentConfig,
    Segmenter,
    TrackConfig,
    Tracker,
    edge_map,
)
from gaitrs import open_frames
from gaitrs.background import background_from_frames, lmeds
from gaitrs.blobs import fill_holes, select_walker
from gaitrs.threshold import automatic_threshold

DOCUMENTED = (InvalidInputError, TypeError)
"""What a bad argument may raise."""

settings.register_profile("default", max_examples=40, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile("soak", max_examples=4000, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
SOAK = os.environ.get("HYPOTHESIS_PROFILE") == "soak"
PROFILE = settings.get_profile("soak" if SOAK else "default")


def examples(n: int):
    """A search of ``n`` examples (a hundred times more in the soak profile)."""
    return settings(PROFILE, max_examples=n * 100 if SOAK else n)


def outcome(call):
    """``call()``'s result, or ``None`` when it raised a documented exception."""
    try:
        return call()
    except DOCUMENTED:
        return None


# --- strategies -------------------------------------------------------------------------------

NASTY_FLOATS = [math.nan, math.inf, -math.inf, -1.0, 0.0, -0.0, 1e-300, 1e300, -1e300, 2.0**63, 10**400, -(10**400)]
"""Past every bound, and ``10**400``, an int no float holds (taken as infinity, not OverflowError)."""
NASTY_INTS = [-(2**70), -(2**63) - 1, -(2**31), -1, 0, 1, 2**31, 2**32, 2**63, 2**70]


def floats_near(low: float, high: float):
    """Floats at, inside and just past ``[low, high]``, and the nasty ones."""
    edges = [low, high, math.nextafter(low, -math.inf), math.nextafter(high, math.inf)]
    return st.one_of(st.sampled_from(edges + NASTY_FLOATS), st.floats(low, high), st.floats(allow_nan=True))


def ints_near(low: int, high: int):
    """Integers at, inside and just past ``[low, high]``, and the nasty ones."""
    return st.one_of(st.sampled_from([low, high, low - 1, high + 1] + NASTY_INTS), st.integers(low, high))


DTYPES = [np.uint8, np.uint8, np.uint8, np.int8, np.uint16, np.int32, np.int64, np.float32, np.float64, np.bool_,
          np.complex64]


@st.composite
def arrays(draw, ndim=None, max_side=24, dtype=None, shape=None):
    """A numpy array of random dtype, shape, content and layout (C, Fortran, strided, reversed)."""
    dtype = np.dtype(dtype if dtype is not None else draw(st.sampled_from(DTYPES)))
    if shape is None:
        ndim = draw(st.sampled_from([0, 1, 2, 2, 2, 3])) if ndim is None else ndim
        shape = tuple(draw(st.lists(st.integers(0, max_side), min_size=ndim, max_size=ndim)))
    content = draw(st.sampled_from(["zeros", "full", "random", "blob", "nan", "inf"]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    layout = draw(st.sampled_from(["C", "F", "strided", "reversed", "transposed"]))
    big = tuple(2 * side for side in shape) if layout == "strided" else shape
    on = True if dtype == np.bool_ else 127 if dtype == np.int8 else 255
    if content == "zeros":
        data = np.zeros(big, dtype)
    elif content == "full":
        data = np.full(big, on, dtype)
    elif content == "blob" and len(big) >= 2:
        data = np.zeros(big, dtype)
        h, w = big[0], big[1]
        data[h // 4 : max(h // 4 + 1, 3 * h // 4), w // 3 : max(w // 3 + 1, 2 * w // 3)] = on
    else:
        data = rng.integers(0, 256, big).astype(dtype) if dtype.kind != "b" else rng.integers(0, 2, big).astype(bool)
        if content in ("nan", "inf") and dtype.kind in "fc" and data.size:
            data.flat[rng.integers(0, data.size, max(1, data.size // 7))] = np.nan if content == "nan" else np.inf
    if layout == "F":
        data = np.asfortranarray(data)
    elif layout == "strided":
        data = data[tuple(slice(None, None, 2) for _ in big)]
    elif layout == "reversed":
        data = data[tuple(slice(None, None, -1) for _ in big)]
    elif layout == "transposed" and data.ndim >= 2:
        data = np.ascontiguousarray(np.swapaxes(data, 0, 1)).swapaxes(0, 1)
    return data


def images(max_side=24):
    """Mostly 2-D uint8 arrays (which are processed, not refused), sometimes anything."""
    return st.one_of(arrays(ndim=2, dtype=np.uint8, max_side=max_side), arrays(ndim=2, dtype=np.uint8, max_side=max_side),
                     arrays(max_side=max_side), st.sampled_from([None, [[0, 255]], 3.0, "mask"]))


@st.composite
def image_pairs(draw, max_side=24):
    """(mask, edges) of one shape, mostly uint8; a pair of different shapes now and then."""
    mask = draw(images(max_side))
    if isinstance(mask, np.ndarray) and draw(st.booleans()):
        edges = draw(arrays(dtype=np.uint8, shape=mask.shape))
    else:
        edges = draw(images(max_side))
    return mask, edges


def valid_models():
    return st.builds(BodyModel, st.floats(8.0, 400.0), st.floats(0.3, 3.0))


@st.composite
def valid_cameras(draw, max_side=64):
    width, height = draw(st.integers(1, max_side)), draw(st.integers(1, max_side))
    focal = draw(st.one_of(st.none(), st.floats(1.0, 1e7)))
    cx = draw(st.one_of(st.none(), st.floats(-width, 2.0 * width)))
    cy = draw(st.one_of(st.none(), st.floats(-height, 2.0 * height)))
    return Camera(width, height, focal, cx, cy)


@st.composite
def valid_poses(draw, spread=1e6):
    fields = {"x": draw(st.floats(-spread, spread)), "y": draw(st.floats(-spread, spread))}
    for name in gaitrs.JOINT_NAMES:
        fields[name] = draw(st.floats(-20.0, 20.0))
    return Pose(**fields)


def assert_finite_pose(pose):
    assert isinstance(pose, Pose)
    values = pose.to_dict()
    assert list(values) == ["x", "y", *gaitrs.JOINT_NAMES]
    assert all(math.isfinite(v) for v in values.values()), values
    assert Pose(**values) == pose  # within every range


def assert_evaluation(evaluation):
    for score in [evaluation.body, *evaluation.parts.values()]:
        assert 0.0 <= score.score <= 1.0 and 0.0 <= score.region_error <= 1.0
        assert math.isfinite(score.boundary_error) and score.boundary_error >= 0
        assert all(math.isfinite(f) for f in (*score.force, *score.boundary_force, *score.region_force))
        assert score.matched_pixels <= score.boundary_pixels


# --- constructors and configs ----------------------------------------------------------------


@examples(80)
@given(floats_near(8.0, 20000.0), floats_near(0.3, 3.0))
def test_body_model_takes_its_range_and_refuses_the_rest(stature, width):
    model = outcome(lambda: BodyModel(stature, width))
    inside = 8.0 <= stature <= 20000.0 and 0.3 <= width <= 3.0
    assert (model is not None) == inside
    if model is not None:
        assert (model.stature, model.width) == (stature, width)
        assert pickle.loads(pickle.dumps(model)) == model


@examples(80)
@given(ints_near(1, 16384), ints_near(1, 16384), st.one_of(st.none(), floats_near(1.0, 1e7)),
       st.one_of(st.none(), floats_near(-16384.0, 32768.0)))
def test_camera_takes_its_range_and_refuses_the_rest(width, height, focal, cx):
    camera = outcome(lambda: Camera(width, height, focal, cx))
    inside = 1 <= width <= 16384 and 1 <= height <= 16384
    inside &= focal is None or 1.0 <= focal <= 1e7
    inside &= cx is None or -16384 <= cx <= 32768
    assert (camera is not None) == inside, (width, height, focal, cx)
    if camera is not None:
        assert (camera.width, camera.height) == (width, height)
        assert all(math.isfinite(v) for v in (camera.focal, camera.cx, camera.cy))


def test_a_bad_side_names_the_value_given():
    with pytest.raises(InvalidInputError, match=r"width = -1 is outside"):
        Camera(-1, 5)
    with pytest.raises(InvalidInputError, match=r"71 bits"):
        Camera(2**70, 5)
    with pytest.raises(TypeError):
        Camera(1.5, 5)


@examples(80)
@given(st.dictionaries(st.sampled_from(["mu", "rho", "alpha_arm", "alpha_leg", "alpha_trunk", "alpha_body"]),
                       floats_near(0.0, 1.0) | floats_near(1.0, 120.0)))
def test_pef_config_takes_its_range_and_refuses_the_rest(fields):
    config = outcome(lambda: PefConfig(**fields))
    ranges = {"mu": (1.0, 120.0), "rho": (0.0, 120.0)}
    inside = all(ranges.get(name, (0.0, 1.0))[0] <= value <= ranges.get(name, (0.0, 1.0))[1]
                 for name, value in fields.items())
    assert (config is not None) == inside, fields
    if config is not None:
        assert all(getattr(config, name) == value for name, value in fields.items())


TRACK_COUNTS = {"search_radius": (0, 50), "max_iterations": (0, 1000), "polish_rounds": (0, 20), "passes": (1, 20),
                "arm_passes": (0, 20), "particles": (0, 100_000), "particle_layers": (1, 50)}
TRACK_REALS = {"gamma": (0.0, 10.0), "epsilon": (0.0, 10.0), "delta": (0.0, 1.0), "polish_step": (0.0, 45.0),
               "failure_score": (0.0, 1.0), "failure_ratio": (0.0, 100.0), "coverage_weight": (0.0, 10.0),
               "change_window": (0.0, 100.0),
               "arm_rhythm": (0.0, 1.0), "particle_spread": (0.0, 90.0)}


@st.composite
def track_fields(draw):
    counts = {name: draw(ints_near(*bounds)) for name, bounds in TRACK_COUNTS.items() if draw(st.booleans())}
    reals = {name: draw(floats_near(*bounds)) for name, bounds in TRACK_REALS.items() if draw(st.booleans())}
    return counts | reals


@examples(100)
@given(track_fields())
def test_track_config_takes_its_range_and_refuses_the_rest(fields):
    config = outcome(lambda: TrackConfig(**fields))
    bounds = TRACK_COUNTS | TRACK_REALS
    inside = all(bounds[name][0] <= value <= bounds[name][1] for name, value in fields.items())
    assert (config is not None) == inside, fields
    if config is not None:
        assert all(getattr(config, name) == value for name, value in fields.items())
        assert pickle.loads(pickle.dumps(config)) == config


def test_track_config_of_the_wrong_type_is_a_type_error():
    for fields in [{"search_radius": 3.0}, {"mirror_far_arm": 2}, {"cut_rhythm": 2}, {"gamma": "1"}, {"pef": 1}]:
        with pytest.raises(TypeError):
            TrackConfig(**fields)


@examples(80)
@given(st.dictionaries(st.sampled_from(["x", "y", *gaitrs.JOINT_NAMES]), floats_near(-170.0, 170.0)),
       st.dictionaries(st.sampled_from(["x", "y", *gaitrs.JOINT_NAMES]), floats_near(-1e6, 1e6), max_size=3))
def test_a_pose_is_finite_and_within_its_ranges_or_refused(fields, changes):
    pose = outcome(lambda: Pose(**({"x": 0.0, "y": 0.0} | fields)))
    if pose is not None:
        assert_finite_pose(pose)
        changed = outcome(lambda: pose.replace(**changes))
        if changed is not None:
            assert_finite_pose(changed)


# --- render, landmarks, place_on_floor ---------------------------------------------------------


@examples(60)
@given(valid_models(), valid_poses(), valid_cameras(), st.sampled_from([1, -1, 1, -1, 0, 2, 2**70]))
def test_render_gives_uint8_images_of_the_cameras_size(model, pose, camera, direction):
    rendered = outcome(lambda: gaitrs.render(model, pose, camera, direction))
    assert (rendered is not None) == (direction in (1, -1))
    if rendered is not None:
        mask, labels = rendered
        assert mask.shape == labels.shape == (camera.height, camera.width)
        assert mask.dtype == labels.dtype == np.uint8
        assert set(np.unique(mask)) <= {0, 255} and labels.max() <= len(gaitrs.PART_NAMES)
        assert np.array_equal(mask > 0, labels > 0)


@examples(60)
@given(valid_models(), valid_poses(), valid_cameras(), floats_near(-1e6, 1e6))
@example(BodyModel(25, 0.4), Pose(x=0, y=0), Camera(1, 1, 1, 0, 0), 0.0)  # a shoulder behind the camera
def test_landmarks_and_floor_placement_are_finite_or_refused(model, pose, camera, floor_row):
    points = gaitrs.landmarks(model, pose, camera)
    assert len(points) == 16 and all(math.isfinite(c) for point in points.values() for c in point)
    placed = outcome(lambda: gaitrs.place_on_floor(model, pose, camera, floor_row))
    if placed is not None:
        assert_finite_pose(placed)


# --- the PEF ---------------------------------------------------------------------------------


@examples(80)
@given(image_pairs(), valid_models(), valid_poses(spread=100), st.one_of(st.none(), st.builds(
    PefConfig, mu=st.floats(1.0, 120.0), rho=st.floats(0.0, 120.0), alpha_body=st.floats(0.0, 1.0))))
def test_evaluate_scores_in_zero_one_or_refuses(pair, model, pose, config):
    mask, edges = pair
    shape = mask.shape if isinstance(mask, np.ndarray) else ()
    camera = Camera(shape[1], shape[0]) if len(shape) == 2 and 1 <= min(shape) else Camera(16, 16)
    evaluation = outcome(lambda: gaitrs.evaluate(mask, edges, pose, model, camera, 1, config))
    usable = all(isinstance(a, np.ndarray) and a.ndim == 2 and a.dtype == np.uint8 and a.size for a in pair)
    assert (evaluation is not None) == (usable and mask.shape == edges.shape)
    if evaluation is not None:
        assert_evaluation(evaluation)
        observation = Observation(mask, edges, config)
        assert observation.evaluate(pose, model, camera).score == evaluation.score


def test_evaluate_takes_any_layout_and_the_largest_sides():
    model, pose = BodyModel(100), Pose(x=50, y=50)
    full = np.full((120, 100), 255, np.uint8)
    for mask in (full, full[::-1, ::-1].copy()[::-1, ::-1], np.asfortranarray(full), np.full((240, 200), 255, np.uint8)[::2, ::2]):
        assert gaitrs.evaluate(mask, mask, pose, model, Camera(100, 120)).score == pytest.approx(0.0, abs=0.3)
    for shape in [(1, 16384), (16384, 1)]:
        line = np.full(shape, 255, np.uint8)
        assert_evaluation(gaitrs.evaluate(line, line, pose, model, Camera(shape[1], shape[0])))
    for shape in [(1, 16385), (16385, 1), (0, 5)]:
        with pytest.raises(InvalidInputError, match="1 to 16384 pixels"):
            gaitrs.evaluate(np.zeros(shape, np.uint8), np.zeros(shape, np.uint8), pose, model, Camera(1, 1))


@examples(30)
@given(st.lists(image_pairs(max_side=20), min_size=0, max_size=3), valid_poses(spread=30),
       st.lists(st.sampled_from([1, -1, 0, 2**70]), min_size=0, max_size=3), floats_near(8.0, 20000.0))
def test_fit_width_is_a_width_in_its_range_none_or_refused(pairs, pose, directions, stature):
    observations = [o for o in (outcome(lambda p=p: Observation(*p)) for p in pairs) if o is not None]
    width = outcome(lambda: gaitrs.fit_width(observations, [pose] * len(observations), directions, stature))
    if width is not None:
        assert 0.6 <= width <= 1.6


# --- the tracker -----------------------------------------------------------------------------


def walker_frames(count=3, stature=40.0, size=(64, 64), direction=1):
    """(mask, edges) of a small rendered walker stepping across."""
    model, camera = BodyModel(stature), Camera(*size)
    frames = []
    for i in range(count):
        pose = Pose(x=size[0] / 2 + i, y=size[1] / 2, hip_r=15 - 5 * i, hip_l=-15 + 5 * i, knee_r=10)
        mask, _ = gaitrs.render(model, pose, camera, direction)
        frames.append((mask, edge_map(mask)))
    return frames


@examples(60)
@given(st.lists(image_pairs(max_side=32), min_size=1, max_size=4))
def test_tracker_step_gives_a_finite_pose_none_or_refuses(frames):
    tracker = Tracker()
    for mask, edges in frames:
        try:
            pose = tracker.step(mask, edges)
        except DOCUMENTED:
            continue
        if pose is not None:
            assert_finite_pose(pose)
            assert math.isfinite(tracker.score) and tracker.direction in (1, -1)
            assert tracker.status in ("tracked", "initialized", "recovered", "uncertain")
        else:
            assert tracker.status in ("no person", "not started") and tracker.score is None


@examples(25)
@given(st.lists(image_pairs(max_side=32), min_size=0, max_size=5))
def test_tracker_track_yields_finite_poses_or_refuses(frames):
    try:
        results = list(Tracker().track(frames))
    except DOCUMENTED:
        return
    assert len(results) == len(frames)
    for result in results:
        if result.pose is not None:
            assert_finite_pose(result.pose)
            assert math.isfinite(result.score)


@st.composite
def runnable_track_configs(draw):
    """Configs at their bounds, the costly counts kept to what a test can afford."""
    fields = {name: draw(st.sampled_from(bounds)) for name, bounds in TRACK_REALS.items() if draw(st.booleans())}
    cheap = {"search_radius": (0, 1, 50), "max_iterations": (0, 1, 1000), "polish_rounds": (0, 20), "passes": (1, 20),
             "arm_passes": (0, 20), "particles": (0, 0, 1, 40), "particle_layers": (1, 3)}
    fields |= {name: draw(st.sampled_from(values)) for name, values in cheap.items() if draw(st.booleans())}
    if fields.get("passes", 1) * max(fields.get("search_radius", 3), fields.get("max_iterations", 8)) > 1000:
        fields["passes"] = 1
    return TrackConfig(**fields, pef=draw(st.sampled_from([None, PefConfig(mu=1, rho=0, alpha_body=0),
                                                           PefConfig(mu=120, rho=120, alpha_arm=1, alpha_leg=1)])))


@examples(25)
@given(runnable_track_configs(), st.sampled_from([1, -1]))
def test_a_tracker_at_its_configs_bounds_gives_finite_poses(config, direction):
    tracker = Tracker(BodyModel(40), config=config)
    for mask, edges in walker_frames(direction=direction) + [(np.zeros((64, 64), np.uint8),) * 2]:
        pose = tracker.step(mask, edges)
        if pose is not None:
            assert_finite_pose(pose)
            assert math.isfinite(tracker.score)


def test_silhouettes_too_short_for_a_body_model_are_no_person():
    """Without a model, the stature is the first silhouette's height: under 8 rows no model fits."""
    tracker = Tracker()
    for rows in (1, 2, 7):
        speck = np.zeros((64, 64), np.uint8)
        speck[5 : 5 + rows, 5:9] = 255
        assert tracker.step(speck, speck) is None and tracker.status == "no person"
    assert gaitrs.fit_build([(speck, speck)]) is None
    mask, edges = walker_frames(1)[0]
    assert tracker.step(mask, edges) is not None


def test_a_large_all_white_frame_is_tracked_to_a_finite_pose():
    white = np.full((600, 400), 255, np.uint8)
    tracker = Tracker()
    pose = tracker.step(white, edge_map(white))
    assert_finite_pose(pose)


def mostly(valid, hostile):
    """Mostly ``valid`` draws, so that the ``hostile`` part is what a check meets."""
    return st.one_of(valid, valid, valid, hostile)


POSE_FIELDS = st.lists(st.floats(-10.0, 10.0), min_size=12, max_size=12)


@examples(40)
@given(st.tuples(mostly(st.just("tracked"), st.sampled_from(["no person", "bogus"])),
                 mostly(st.floats(0.0, 1.0), st.one_of(st.none(), floats_near(0.0, 1.0))),
                 mostly(st.sampled_from([1, -1]), st.sampled_from([None, 0, 2])),
                 mostly(st.tuples(POSE_FIELDS, st.none(), st.tuples(st.floats(0, 64), st.floats(0, 64))),
                        st.one_of(st.none(), st.tuples(st.lists(floats_near(-10.0, 10.0), min_size=11, max_size=13),
                                                       st.none(), st.tuples(floats_near(0, 64), floats_near(0, 64))))),
                 mostly(st.lists(st.lists(st.floats(-10.0, 10.0), min_size=13, max_size=13), max_size=2),
                        st.lists(st.lists(floats_near(-10.0, 10.0), min_size=12, max_size=14), max_size=2))))
@example(("tracked", math.nan, 1, None, []))
@example(("tracked", 0.1, 1, ([32.0, 32.0] + [0.0] * 10, None, (math.nan, 5.0)), []))
@example(("tracked", 0.1, 1, ([32.0, 32.0] + [0.0] * 10, None, (1.0, 5.0)), [[math.inf] * 13]))
def test_a_tracker_refuses_a_bad_pickled_state(state):
    tracker = Tracker(BodyModel(40))
    tracker.step(*walker_frames(1)[0])
    native = tracker._native
    try:
        native.__setstate__(state)
    except DOCUMENTED:
        return
    if native.score is not None:
        assert math.isfinite(native.score)
    for mask, edges in walker_frames(2):
        pose = native.step(mask, edges)
        if pose is not None:
            assert_finite_pose(pose)


# --- panics ----------------------------------------------------------------------------------


@pytest.mark.parametrize("detached", [False, True])
def test_a_rust_panic_reaches_python_as_internal_error(detached):
    """A panic in Rust code, with the GIL held or released, is an ``InternalError`` (an
    ``Exception``, unlike pyo3's ``PanicException``) naming its place, and gaitrs goes on."""
    with pytest.raises(InternalError, match=r"internal error in gaitrs at crates/.*\.rs:\d+: boom \(a bug") as caught:
        gaitrs._native._panic_for_test("boom", detached=detached)
    assert isinstance(caught.value, RuntimeError) and isinstance(caught.value, gaitrs.GaitrsError)
    assert gaitrs.render(BodyModel(40), Pose(x=32, y=32), Camera(64, 64))[0].any()


# --- segmentation ----------------------------------------------------------------------------


def segmenter_configs():
    return st.builds(SegmentConfig, noise_multiple=floats_near(1e-3, 1000.0), open_size=ints_near(0, 255),
                     close_size=ints_near(0, 7), max_hole=floats_near(0.0, 1.0), shadow_band=floats_near(0.0, 1.0),
                     edge_threshold=floats_near(0.0, 1000.0))


@examples(60)
@given(st.data())
def test_segment_config_takes_its_range_and_refuses_the_rest(data):
    config = outcome(lambda: data.draw(segmenter_configs()))
    if config is not None:
        assert 0 <= config.open_size <= 255 and 0 < config.noise_multiple <= 1000 and math.isfinite(config.edge_threshold)


def assert_mask(image, shape):
    assert isinstance(image, np.ndarray) and image.dtype == np.uint8 and image.shape == shape
    assert set(np.unique(image)) <= {0, 255}


@examples(80)
@given(arrays(max_side=16), floats_near(0.0, 1.0), st.lists(arrays(max_side=16), min_size=1, max_size=3))
@example(np.zeros((1, 1, 3), np.uint8), 3.4028235677973366e38, [np.zeros((1, 1, 3), np.uint8)])  # past float32
def test_a_segmenter_gives_binary_masks_or_refuses(background, threshold, frames):
    segmenter = outcome(lambda: Segmenter(background, threshold, SegmentConfig(open_size=1, close_size=3)))
    if segmenter is None:
        return
    for frame in frames:
        result = outcome(lambda: segmenter(frame))
        if result is not None:
            for image in result:
                assert_mask(image, background.shape[:2])


@examples(60)
@given(st.lists(arrays(ndim=3, max_side=16), min_size=0, max_size=4), st.sampled_from([None, 1, 3]))
def test_a_segmenter_from_frames_segments_them_or_refuses(frames, open_size):
    config = SegmentConfig() if open_size is None else SegmentConfig(open_size=open_size)
    segmenter = outcome(lambda: Segmenter.from_frames(frames, config))
    if segmenter is None:
        return
    assert 0 <= segmenter.threshold < math.inf
    for frame in frames:
        mask, edges = segmenter(frame)
        assert_mask(mask, frame.shape[:2])
        assert_mask(edges, frame.shape[:2])


@examples(80)
@given(images(), st.one_of(st.none(), arrays(max_side=24)), floats_near(0.0, 1020.0))
def test_edge_map_is_binary_and_near_the_silhouette_or_refuses(mask, image, threshold):
    """Edges lie on the silhouette or a pixel beside it (the masked image's step is on both
    sides of its boundary)."""
    if isinstance(mask, np.ndarray) and isinstance(image, np.ndarray) and mask.ndim == 2 and image.ndim >= 2:
        image = image[: mask.shape[0], : mask.shape[1]]
    edges = outcome(lambda: edge_map(mask, image, threshold))
    if edges is not None:
        assert_mask(edges, mask.shape)
        near = cv2.dilate(np.where(mask > 0, 255, 0).astype(np.uint8), np.ones((3, 3), np.uint8)) if mask.size else mask
        assert not (edges & ~near).any()


@examples(60)
@given(images(), st.one_of(st.none(), st.tuples(floats_near(0, 24), floats_near(0, 24))), floats_near(0.0, 1e6))
def test_select_walker_and_fill_holes_keep_a_binary_mask_or_refuse(mask, previous, max_area):
    blob = outcome(lambda: select_walker(mask, previous))
    if blob is not None:
        assert_mask(blob.mask, mask.shape)
        assert blob.mask.any() and all(math.isfinite(c) for c in blob.centroid)
        filled = fill_holes(blob.mask, max_area)
        assert_mask(filled, mask.shape) and (filled >= blob.mask).all()


@examples(60)
@given(arrays(max_side=12))
def test_lmeds_is_finite_or_refuses(samples):
    location = outcome(lambda: lmeds(samples))
    if location is not None:
        assert location.dtype == np.float32 and location.shape == samples.shape[1:]
        assert np.all(np.isfinite(location))


@examples(40)
@given(st.lists(arrays(ndim=3, max_side=10, dtype=np.uint8), min_size=1, max_size=3), floats_near(1e-3, 1000.0))
def test_the_background_and_its_threshold_are_finite_or_refused(frames, multiple):
    background = outcome(lambda: background_from_frames(frames))
    if background is None:
        return
    levels = np.clip(np.rint(background), 0, 255).astype(np.uint8)
    threshold = outcome(lambda: automatic_threshold(frames, levels, multiple))
    if threshold is not None:
        assert 0 <= threshold < math.inf


def test_a_one_pixel_frame_is_segmented():
    """OpenCV takes a 1 × 1 array for a scalar in places: the walker's blob of one pixel."""
    segmenter = Segmenter(np.zeros((1, 1, 3)), 0.1)
    mask, edges = segmenter(np.full((1, 1, 3), 255, np.uint8))
    assert mask.tolist() == [[255]] and edges.shape == (1, 1)


@pytest.fixture(scope="module")
def frame_folder(tmp_path_factory):
    folder = tmp_path_factory.mktemp("frames")
    for i in range(4):
        cv2.imwrite(str(folder / f"{i}.png"), np.full((6, 8, 3), 40 * i, np.uint8))
    return folder


@examples(60)
@given(start=ints_near(0, 4), end=st.one_of(st.none(), ints_near(0, 5)), fps=st.one_of(st.none(), floats_near(0.01, 1e4)),
       kind=st.sampled_from(["auto", "frames", "silhouettes", "video", "movie", ""]))
def test_open_frames_reads_its_range_or_refuses(frame_folder, start, end, fps, kind):
    source = outcome(lambda: open_frames(frame_folder, kind, start, end, fps))
    if source is None:
        return
    frames = list(source)
    assert [frame.index for frame in frames] == list(range(start, min(4, end if end is not None else 4)))
    assert all(math.isfinite(frame.time_s) and frame.time_s >= 0 for frame in frames)
    assert 0.01 <= source.fps <= 1e4 and source.truncation is None
