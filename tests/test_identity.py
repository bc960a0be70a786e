"""Left and right kept apart over a run (gaitrs.identity, the Rust crate's identity module)."""

import math

import pytest

import gaitrs
from gaitrs.identity import LimbIdentity, exchanged, keep_apart
from gaitrs.tracking import TrackedFrame


def walk(frames: int, direction: int = 1) -> list[TrackedFrame]:
    """A walk's legs and arms: hips in anti-phase, knees flexing in swing, 25 frames/s."""
    out = []
    for i in range(frames):
        phase = 2 * math.pi * i / 28
        pose = gaitrs.Pose(100, 150, hip_l=5 + 22 * math.sin(phase), hip_r=5 - 22 * math.sin(phase),
                           knee_l=30 + 28 * math.sin(phase + 0.9), knee_r=30 - 28 * math.sin(phase + 0.9),
                           shoulder_l=-12 * math.sin(phase), shoulder_r=12 * math.sin(phase))
        out.append(TrackedFrame(i, pose, "tracked", 0.05, direction, (0.01, 0.0)))
    return out


def test_frames_fitted_the_wrong_way_round_are_put_back_and_their_evidence_with_them():
    truth = walk(80)
    wrong = set(range(20, 31)) | {55}
    fitted = [frame if frame.index not in wrong else
              TrackedFrame(frame.index, exchanged(frame.pose, "legs"), "recovered", 0.05, 1, (-0.01, 0.0))
              for frame in truth]
    out = list(keep_apart(fitted))
    assert [frame.index for frame in out] == list(range(80))
    assert [frame.pose for frame in out] == [frame.pose for frame in truth]
    assert all(frame.evidence == (0.01, 0.0) for frame in out)
    assert out[25].status == "recovered"


def test_runs_are_labelled_apart_and_frames_without_a_pose_pass_in_order():
    first, second = walk(30), walk(30, -1)
    gap = TrackedFrame(30, None, "no person", None)
    second = [TrackedFrame(31 + f.index, exchanged(f.pose, "legs"), f.status, f.score, -1, (-0.01, 0.0)) for f in second]
    out = list(keep_apart([*first, gap, *second]))
    assert [frame.index for frame in out] == list(range(61))
    assert out[30].pose is None
    # the second run's evidence says each frame fits better exchanged: the whole run is put back
    assert [frame.pose for frame in out[31:]] == [f.pose for f in walk(30, -1)]


def test_lag_zero_gives_frames_as_fitted_at_once():
    frames = walk(10)
    fitted = [TrackedFrame(f.index, exchanged(f.pose, "legs"), f.status, f.score, 1, (-0.05, 0.0)) if f.index == 4 else f
              for f in frames]
    identity = LimbIdentity(active=False)
    assert [identity.add(frame) for frame in fitted] == [[frame] for frame in fitted]


def test_a_frame_is_given_back_once_lag_more_have_come():
    identity = LimbIdentity(lag=5)
    ready = [len(identity.add(frame)) for frame in walk(12)]
    assert ready == [0] * 5 + [1] * 7
    assert len(identity.finish()) == 5


def test_the_labeller_refuses_what_it_cannot_weigh():
    with pytest.raises(gaitrs.InvalidInputError, match="legs"):
        gaitrs._native.Labeller("feet")
    with pytest.raises(gaitrs.InvalidInputError, match="lag"):
        gaitrs._native.Labeller("legs", lag=0)
    labeller = gaitrs._native.Labeller("legs")
    with pytest.raises(gaitrs.InvalidInputError, match="finite"):
        labeller.push(gaitrs.Pose(1, 2), float("nan"))
