"""The tracker from Python, on synthetic walkers rendered from real motion."""

import numpy as np
import pytest

import gaitrs
from gaitrs import InvalidInputError, Tracker, synth
from gaitrs.tracking import silhouette_height


def clean_frames(walker, frames):
    """Clean observations of a synthetic walk: the true silhouette and the model's ideal edges
    (edges from real images come with the video issue)."""
    scene = synth.Scene(noise=0.0, blur=0.0)
    model, camera = gaitrs.BodyModel(walker.stature, walker.width), scene.camera()
    for frame in synth.render_sequence(walker, scene, frames=frames):
        mask, labels = gaitrs.render(model, frame.pose, camera, walker.direction)
        edges = np.zeros_like(mask)
        change = (labels[1:, :] != labels[:-1, :])
        edges[1:, :] |= change & (labels[1:, :] > 0)
        edges[:-1, :] |= change & (labels[:-1, :] > 0)
        change = (labels[:, 1:] != labels[:, :-1])
        edges[:, 1:] |= change & (labels[:, 1:] > 0)
        edges[:, :-1] |= change & (labels[:, :-1] > 0)
        yield frame, (mask, edges)


@pytest.mark.parametrize("direction", [1, -1])
def test_the_tracker_initializes_by_itself_and_finds_the_facing(direction):
    walker = synth.Walker(stature=180, direction=direction)
    tracker = Tracker(model=gaitrs.BodyModel(180))
    shots = list(clean_frames(walker, 8))
    results = list(tracker.track(observation for _, observation in shots))
    assert results[0].status == "initialized"
    assert all(r.status in ("tracked", "recovered") for r in results[1:])
    assert tracker.direction == direction
    errors = [abs(r.pose.x - shot.pose.x) for r, (shot, _) in zip(results, shots)]
    assert max(errors) < 4.0, errors


def test_the_stature_is_taken_from_the_first_silhouette():
    walker = synth.Walker(stature=150)
    tracker = Tracker()
    (shot, (mask, edges)), = list(clean_frames(walker, 1))
    assert tracker.step(mask, edges) is not None
    assert tracker.model.stature == pytest.approx(150, abs=12)


def test_an_empty_frame_has_no_person():
    tracker = Tracker()
    empty = np.zeros((288, 384), np.uint8)
    assert tracker.step(empty, empty) is None
    assert tracker.status == "no person" and tracker.score is None


def test_bad_frames_are_refused():
    tracker = Tracker()
    with pytest.raises(InvalidInputError, match="mask must be"):
        tracker.step(np.zeros((10, 10), np.float32), np.zeros((10, 10), np.uint8))
    with pytest.raises(InvalidInputError, match="edges is"):
        tracker.step(np.zeros((10, 10), np.uint8), np.zeros((10, 11), np.uint8))


def test_a_frame_given_as_an_observation_is_tracked_as_the_frame_itself():
    from gaitrs._native import _Tracker

    walker = synth.Walker(stature=160)
    frames = [observation for _, observation in clean_frames(walker, 6)]
    key_poses = gaitrs.key_poses.as_array().tolist()
    by_frames, by_observations = _Tracker(key_poses), _Tracker(key_poses)
    for mask, edges in frames:
        pose = by_observations.step_observation(gaitrs.Observation(mask, edges))
        assert pose == by_frames.step(mask, edges) and pose is not None
        assert (by_observations.status, by_observations.score) == (by_frames.status, by_frames.score)
    with pytest.raises(InvalidInputError, match="PEF constants"):
        by_observations.step_observation(gaitrs.Observation(*frames[0], gaitrs.PefConfig(mu=7.0)))
    with pytest.raises(InvalidInputError, match="camera"):
        by_observations.step_observation(gaitrs.Observation(np.zeros((10, 10), np.uint8), np.zeros((10, 10), np.uint8)))


def test_track_takes_observations_for_frames_and_fits_the_same_model():
    walker = synth.Walker(stature=150, width=1.1)
    frames = [observation for _, observation in clean_frames(walker, 30)]
    by_frames, by_observations = Tracker(), Tracker()
    expected = list(by_frames.track(frames))
    got = list(by_observations.track(gaitrs.Observation(mask, edges) for mask, edges in frames))
    assert got == expected and by_observations.model == by_frames.model
    cut = np.zeros((50, 40), np.uint8)
    for rows in ((slice(10, 30)), slice(0, 30), slice(20, 50)):
        cut[:] = 0
        cut[rows, 5:9] = 255
        assert silhouette_height(gaitrs.Observation(cut, cut)) == silhouette_height(cut)
    assert silhouette_height(gaitrs.Observation(np.zeros_like(cut), cut)) is None


def test_a_pickled_tracker_continues_exactly_as_the_original():
    import pickle

    walker = synth.Walker(stature=160)
    frames = [observation for _, observation in clean_frames(walker, 10)]
    tracker = Tracker(model=gaitrs.BodyModel(160))
    for mask, edges in frames[:5]:
        tracker.step(mask, edges)
    copy = pickle.loads(pickle.dumps(tracker))
    assert copy.direction == tracker.direction and copy.score == tracker.score
    for mask, edges in frames[5:]:
        assert copy.step(mask, edges) == tracker.step(mask, edges)
        assert copy.status == tracker.status


def test_a_tracker_pickled_before_its_first_frame_starts_like_a_new_one():
    import pickle

    walker = synth.Walker(stature=160)
    (mask, edges), = [observation for _, observation in clean_frames(walker, 1)]
    fresh, copy = Tracker(), pickle.loads(pickle.dumps(Tracker()))
    assert copy.step(mask, edges) == fresh.step(mask, edges)
    assert copy.status == "initialized"


def test_the_pef_evaluations_are_counted():
    walker = synth.Walker(stature=160)
    tracker = Tracker(model=gaitrs.BodyModel(160))
    assert tracker.evaluations == 0
    counts = []
    for _, (mask, edges) in clean_frames(walker, 3):
        tracker.step(mask, edges)
        counts.append(tracker.evaluations)
    # Initialization alone scores 12 candidates and then searches a 7x7 window twice.
    assert counts[0] > 12 + 2 * 49
    assert counts[0] < counts[1] < counts[2]


def test_track_estimates_the_stature_over_the_first_frames():
    walker = synth.Walker(stature=170, gait="rajagopal")
    tracker = Tracker()
    results = list(tracker.track(observation for _, observation in clean_frames(walker, 30)))
    assert len(results) == 30 and results[0].status == "initialized"
    assert tracker.model.stature == pytest.approx(170, rel=0.015)


@pytest.mark.parametrize(("width", "stature", "direction"), [(0.8, 150, 1), (1.25, 120, -1)])
def test_track_fits_the_build_of_a_lean_and_a_broad_walker(width, stature, direction):
    """Stature within 1.5 % and width within 0.04 (measured within 0.021 on six walkers)."""
    walker = synth.Walker(stature=stature, width=width, direction=direction, gait="schwartz2008_free")
    tracker = Tracker()
    results = list(tracker.track(observation for _, observation in clean_frames(walker, 26)))
    assert len(results) == 26
    assert tracker.model.stature == pytest.approx(stature, rel=0.015)
    assert tracker.model.width == pytest.approx(width, abs=0.04)


def test_a_stature_given_is_kept_and_only_the_build_fitted():
    walker = synth.Walker(stature=150, width=1.2, gait="schwartz2008_free")
    tracker = Tracker(stature=160.0)
    list(tracker.track(observation for _, observation in clean_frames(walker, 26)))
    assert tracker.model.stature == 160.0 and tracker.model.width != 1.0


@pytest.mark.parametrize("x0", [None, 30.0])
def test_the_build_fitted_as_the_frames_are_read_is_fit_builds(x0):
    """With the stature given, the first round is tracked while the frames are read ahead:
    the model is fit_build's on the frames from the first whole one, exactly (entering cut by
    the side or not), with the level camera the tracker made there, as are the poses of a
    tracker given that model."""
    walker = synth.Walker(stature=150, width=1.2, gait="schwartz2008_free", **({} if x0 is None else {"x0": x0}))
    frames = [observation for _, observation in clean_frames(walker, 40)]
    start = next(i for i, (mask, _) in enumerate(frames) if not (mask[:, 0].any() or mask[:, -1].any()))
    assert (start > 0) == (x0 is not None)
    tracker = Tracker(stature=160.0)
    results = list(tracker.track(frames))
    model = gaitrs.fit_build(frames[start : start + 25], tracker.camera, stature=160.0)
    assert (tracker.model.stature, tracker.model.width) == (model.stature, model.width)
    given = list(Tracker(model=model).track(frames))
    assert [r.pose for r in results] == [r.pose for r in given] and [r.status for r in results] == [r.status for r in given]


def test_a_walker_entering_cut_by_the_side_is_tracked_back_from_where_she_is_whole():
    """The first frames show a walker cut by the image's left side; they are tracked backward
    from the frames read ahead, in her facing, and all come out in frame order, the pose near
    the truth."""
    walker = synth.Walker(stature=150, direction=1, x0=30.0)
    shots = list(clean_frames(walker, 40))
    cut = [i for i, (_, (mask, _)) in enumerate(shots) if mask[:, 0].any()]
    assert cut[:1] == [0] and len(cut) >= 2
    tracker = Tracker(model=gaitrs.BodyModel(150))
    results = list(tracker.track(observation for _, observation in shots))
    assert [r.index for r in results] == list(range(40))
    assert all(r.status in ("tracked", "recovered") for r in results[: cut[-1] + 2])  # backward, none initialized
    assert [r.status for r in results].count("initialized") == 0
    assert all(r.direction == 1 for r in results)
    errors = [abs(r.pose.x - shot.pose.x) for r, (shot, _) in zip(results, shots) if r.pose is not None]
    assert np.median(errors) < 2.0, errors


def test_a_walker_leaving_cut_by_the_side_keeps_her_legs():
    """She walks out by the image's right side: the leg out of view has nothing to correct its
    prediction, so each joint is predicted from its last gait cycle (TrackConfig.cut_rhythm),
    not carried on by a constant velocity (which put a thigh 26° off here)."""
    walker = synth.Walker(stature=150, direction=1, x0=215.0)
    shots = list(clean_frames(walker, 60))
    areas = [int((mask > 0).sum()) for _, (mask, _) in shots]
    cut = [mask[:, -1].any() for _, (mask, _) in shots]
    whole = np.median([area for area, side in zip(areas, cut) if area and not side])
    results = list(Tracker(model=gaitrs.BodyModel(150)).track(observation for _, observation in shots))
    legs = ("hip_l", "hip_r", "knee_l", "knee_r")
    errors = [max(abs(getattr(r.pose, j) - getattr(shot.pose, j)) for j in legs)
              for r, (shot, _), area, side in zip(results, shots, areas, cut) if side and area >= whole / 4]
    assert len(errors) >= 5 and max(errors) < 8.0, errors


def test_a_model_given_overrides_the_estimate():
    walker = synth.Walker(stature=150, width=1.2)
    tracker = Tracker(model=gaitrs.BodyModel(140, 0.9))
    list(tracker.track(observation for _, observation in clean_frames(walker, 5)))
    assert (tracker.model.stature, tracker.model.width) == (140, 0.9)


def test_fit_width_refuses_mismatched_lists():
    observation = gaitrs.Observation(np.zeros((20, 30), np.uint8), np.zeros((20, 30), np.uint8))
    with pytest.raises(InvalidInputError, match="as many poses"):
        gaitrs.fit_width([observation], [], [], 100.0)
    with pytest.raises(InvalidInputError, match="direction"):
        gaitrs.fit_width([observation], [gaitrs.Pose(x=10, y=10)], [0], 100.0)
    assert gaitrs.fit_width([], [], [], 100.0) is None
    assert gaitrs.fit_build([(np.zeros((20, 30), np.uint8),) * 2]) is None


def test_silhouette_height_ignores_a_person_cut_by_the_image():
    mask = np.zeros((50, 20), np.uint8)
    mask[10:40, 5:8] = 1
    assert gaitrs.tracking.silhouette_height(mask) == 30
    mask[0:5, 5] = 1
    assert gaitrs.tracking.silhouette_height(mask) is None
    assert gaitrs.tracking.silhouette_height(np.zeros((5, 5), np.uint8)) is None


def test_a_walker_who_reappears_is_initialized_again():
    walker = synth.Walker(stature=170)
    frames = [observation for _, observation in clean_frames(walker, 12)]
    blank = (np.zeros_like(frames[0][0]), np.zeros_like(frames[0][1]))
    tracker = Tracker(model=gaitrs.BodyModel(170))
    statuses = [r.status for r in tracker.track(frames[:5] + [blank, blank] + frames[7:])]
    assert statuses[5:7] == ["no person", "no person"]
    assert statuses[7] == "initialized"
    assert all(s in ("tracked", "recovered") for s in statuses[8:])


def test_a_walker_who_turns_round_is_followed_in_the_new_facing():
    right = synth.Walker(stature=170, direction=1, x0=150.0)
    left = synth.Walker(stature=170, direction=-1, x0=200.0, phase=0.5)
    first = list(clean_frames(right, 8))
    second = list(clean_frames(left, 10))
    tracker = Tracker(model=gaitrs.BodyModel(170))
    facings = []
    for _, (mask, edges) in first + second:
        tracker.step(mask, edges)
        facings.append(tracker.direction)
    assert facings[:8] == [1] * 8
    # The turn is caught on the first frame after it (measured); a frame of latency is allowed.
    assert facings[9:] == [-1] * 9, facings


def test_the_config_is_taken_checked_and_kept_by_pickle():
    import pickle

    walker = synth.Walker(stature=160)
    frames = [observation for _, observation in clean_frames(walker, 6)]
    never = gaitrs.TrackConfig(failure_score=1.0)
    assert never.failure_score == 1.0 and never.search_radius == 3
    tracker = Tracker(model=gaitrs.BodyModel(160), config=never)
    statuses = [r.status for r in tracker.track(frames)]
    assert "recovered" not in statuses
    copy = pickle.loads(pickle.dumps(tracker))
    assert copy._native.step(*frames[0]) is not None
    for bad in [dict(gamma=-1.0), dict(passes=0), dict(failure_score=float("nan"))]:
        with pytest.raises(InvalidInputError):
            gaitrs.TrackConfig(**bad)
