"""Left and right kept apart over a run (gaitrs.identity, the Rust crate's identity module)."""

import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import gaitrs
from gaitrs import gait_cycles
from gaitrs.identity import ARM_HIPS_APART, LIMBS, LimbIdentity, exchanged, gait_prior, keep_apart
from gaitrs.tracking import TrackedFrame


def walk(frames: int, direction: int = 1, first: int = 0, gait: str = "rajagopal") -> list[TrackedFrame]:
    """A real gait cycle walked at 25 frames/s (1.15 s a cycle), the pelvis moving 3 px a frame
    the way the walker faces, a small S rise for exchanging the legs in every frame."""
    cycle = gait_cycles.load(gait)
    out = []
    for i in range(frames):
        angles = dict(zip(gait_cycles.JOINT_NAMES, map(float, cycle.angles(0.3 + i / (1.15 * 25)))))
        pose = gaitrs.Pose(100 + 3 * direction * i, 150, **angles)
        out.append(TrackedFrame(first + i, pose, "tracked", 0.05, direction, (0.005, 0.0)))
    return out


def flipped(frame: TrackedFrame) -> TrackedFrame:
    """``frame`` fitted the wrong way round, as a fit started again from the key poses gives it:
    its evidence a little for the labelling as fitted, as a fit biased toward itself gives."""
    return TrackedFrame(frame.index, exchanged(frame.pose, "legs"), "recovered", frame.score, frame.direction, (0.005, 0.0))


def test_frames_fitted_the_wrong_way_round_are_put_back_in_either_direction():
    for direction in (1, -1):
        truth = walk(80, direction)
        wrong = set(range(20, 31)) | {55}
        out = list(keep_apart([flipped(f) if f.index in wrong else f for f in truth]))
        assert [frame.index for frame in out] == list(range(80))
        assert [frame.pose for frame in out] == [frame.pose for frame in truth], direction
        # the evidence now of the legs as given back: against exchanging them again
        assert out[25].evidence == (-0.005, 0.0) and out[24].status == "recovered"


def test_a_run_fitted_the_wrong_way_round_throughout_is_put_back_by_the_evidence():
    truth = walk(60)
    fitted = [TrackedFrame(f.index, exchanged(f.pose, "legs"), f.status, f.score, 1, (-0.01, 0.0)) for f in truth]
    assert [frame.pose for frame in keep_apart(fitted)] == [frame.pose for frame in truth]


def test_runs_are_labelled_apart_and_frames_without_a_pose_pass_in_order():
    first, second = walk(30), walk(30, -1, first=31, gait="cgm23")
    gap = TrackedFrame(30, None, "no person", None)
    out = list(keep_apart([*first, gap, *[flipped(f) if f.index in (40, 41, 42) else f for f in second]]))
    assert [frame.index for frame in out] == list(range(61))
    assert out[30].pose is None
    assert [frame.pose for frame in out[31:]] == [f.pose for f in second]


def test_lag_zero_gives_frames_as_fitted_at_once():
    frames = walk(10)
    fitted = [flipped(f) if f.index == 4 else f for f in frames]
    identity = LimbIdentity(active=False)
    assert [identity.add(frame) for frame in fitted] == [[frame] for frame in fitted]


def test_a_frame_is_given_back_once_lag_more_have_come():
    identity = LimbIdentity(lag=5, floor=False)
    ready = [len(identity.add(frame)) for frame in walk(12)]
    assert ready == [0] * 5 + [1] * 7
    assert len(identity.finish()) == 5


def test_the_prior_paces_the_cycle_by_the_frame_rate():
    assert len(gait_prior(25.0)) == 40 and len(gait_prior(50.0)) == 80 and len(gait_prior(1.0)) == 8
    hips = [row[0] - row[2] for row in gait_prior(25.0)]  # hip_l − hip_r over the cycle
    assert min(hips) < -30 < 30 < max(hips)  # the legs swing half a cycle apart


def test_the_labeller_refuses_what_it_cannot_weigh():
    prior = list(gait_prior(25.0))
    with pytest.raises(gaitrs.InvalidInputError, match="8 phases"):
        gaitrs._native.Labeller(prior[:7])
    with pytest.raises(gaitrs.InvalidInputError, match="lag"):
        gaitrs._native.Labeller(prior, lag=0)
    labeller = gaitrs._native.Labeller(prior)
    with pytest.raises(gaitrs.InvalidInputError, match="finite"):
        labeller.push(gaitrs.Pose(1, 2), float("nan"))


def legs(frame: TrackedFrame) -> tuple[float, ...]:
    """A frame's leg angles, left then right."""
    return tuple(getattr(frame.pose, f"{joint}_{side}") for side in "lr" for joint in LIMBS["legs"])


def test_each_frames_arms_swing_against_its_legs():
    # a walk whose arms were fitted the wrong way round in some frames where the legs stand
    # apart (and in one by their crossing, where the arms' swing says nothing)
    truth = walk(80)
    wrong = {6, 7, 8, 20, 21, 36, 28}
    fitted = [dataclasses.replace(f, pose=exchanged(f.pose, "arms")) if f.index in wrong else f for f in truth]
    out = list(keep_apart(fitted))
    back = [frame.index for frame, t in zip(out, truth) if frame.pose != t.pose]
    assert back == [28], back  # put back all but the one at the crossing (hips 10° apart)
    assert abs(truth[28].pose.hip_l - truth[28].pose.hip_r) < ARM_HIPS_APART


def standing(index: int, near_lower: float) -> tuple:
    """Soles (left, right) of frame ``index`` of a walk facing image right, the stance foot
    changing every 10 frames (the right first), the right foot's footprints ``near_lower`` px
    below the left's on a level floor at row 300; the swing foot 10 px up."""
    right = (index // 10) % 2 == 0
    x = 100.0 + 30 * (index // 10)
    down = (x - 8, x + 8, 300.0, 300.0 + (near_lower if right else -near_lower) / 2)
    up = (x + 20 + 3 * (index % 10), x + 36 + 3 * (index % 10), 290.0, 290.0)
    return (up, down) if right else (down, up)


def test_the_floor_puts_back_a_run_whose_image_favours_it_the_wrong_way_round():
    truth = walk(60)
    # exchanged throughout, the evidence a little for it as fitted; the foot fitted as the near
    # (right) one stands 2 px higher than the other on the floor: it is the far one
    fitted = [dataclasses.replace(flipped(f), soles=standing(f.index, -2.0)) for f in truth]
    assert list(map(legs, keep_apart(fitted, floor=False))) == list(map(legs, fitted))
    out = list(keep_apart(fitted))
    assert [frame.pose for frame in out] == [frame.pose for frame in truth]
    assert out[3].soles == fitted[3].soles[::-1]  # the feet now of the legs as given back
    # the same run with its near foot standing lower keeps its legs as fitted
    kept = [dataclasses.replace(f, soles=standing(f.index, 2.0)) for f in fitted]
    assert list(map(legs, keep_apart(kept))) == list(map(legs, fitted))


def test_a_run_is_held_for_the_floor_at_most_floor_seconds():
    identity = LimbIdentity(lag=5, fps=5.0)  # FLOOR_SECONDS at 5 frames/s: 20 frames
    ready = [len(identity.add(frame)) for frame in walk(30)]
    assert ready == [0] * 24 + [20] + [1] * 5
    assert len(identity.finish()) == 5


def test_the_floor_refuses_a_sole_it_cannot_read():
    floor = gaitrs._native.Floor()
    good = (10.0, 20.0, 100.0, 101.0)
    floor.push((good, (10.0, 20.0, 100.0, None)), -1)
    floor.push(None)
    assert floor.verdict() is None
    for bad in ((20.0, 10.0, 100.0, 101.0), (10.0, 20.0, float("nan"), 101.0), (10.0, 20.0, 100.0, float("inf"))):
        with pytest.raises(gaitrs.InvalidInputError, match="a sole is"):
            floor.push((good, bad), 1)


@settings(max_examples=60, deadline=None)
@given(near_lower=st.floats(0.5, 4.0), shift=st.floats(-50.0, 50.0), tilt=st.floats(-0.03, 0.03),
       steps=st.integers(6, 10))
def test_the_floors_verdict_follows_depth_not_the_floors_place_or_tilt(near_lower, shift, tilt, steps):
    # footprints of a walk facing right (the right foot near), 12 frames a step, the right foot's
    # `near_lower` px below the left's on a floor at any height and tilt (rows unrounded: the
    # Rust tests round them as a mask does)
    def verdict(direction: int, lower: float) -> tuple[float, float]:
        floor = gaitrs._native.Floor()
        for step in range(steps):
            x = 100.0 + 40.0 * step
            right = step % 2 == 0
            row = 300.0 + shift + tilt * x + (lower if right else -lower) / 2
            for frame in range(12):
                swing = (x - 48 + 7 * frame, x - 32 + 7 * frame, 290.0, row - 10.0)
                stance = (x - 8, x + 8, 300.0, row)
                floor.push((swing, stance) if right else (stance, swing), direction)
        return floor.verdict()
    lower, t = verdict(1, near_lower)
    assert lower == pytest.approx(near_lower, abs=0.05) and t > 1, (lower, t)
    # facing left the right foot is the far one: the same footprints say the opposite
    flipped = verdict(-1, near_lower)
    assert flipped[0] == pytest.approx(-lower) and flipped[1] == pytest.approx(-t)
