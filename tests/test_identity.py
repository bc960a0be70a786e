"""Left and right kept apart over a run (gaitrs.identity, the Rust crate's identity module)."""

import pytest

import gaitrs
from gaitrs import gait_cycles
from gaitrs.identity import LimbIdentity, exchanged, gait_prior, keep_apart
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
    identity = LimbIdentity(lag=5)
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
