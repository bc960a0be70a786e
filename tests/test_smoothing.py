"""The joint-angle curves' low-pass: the native filter (:func:`gaitrs._native.lowpass`) against
scipy's ``butter`` and ``sosfiltfilt``, and :class:`gaitrs.smoothing.Smoother` against that filter
run over each whole run at once, what it passes and removes, and the frames it holds."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.signal import butter, sosfiltfilt

from gaitrs import JOINT_NAMES, InvalidInputError, Pose, TrackedFrame, smooth_tracked
from gaitrs._native import lowpass
from gaitrs.pipeline import TrackOptions
from gaitrs.results import FrameRecord
from gaitrs.smoothing import BLOCK, CUTOFF_HZ, ORDER, Smoother

FPS = 25.0
FIELDS = ("x", "y", *JOINT_NAMES)


def walk(frames, fps=FPS, spike_at=None, seed=0):
    """Records of a walker whose angles swing at 1 Hz with noise of 1°, ``spike_at`` a frame
    whose knees jump 30° (a frame re-initialized onto the wrong leg)."""
    rng = np.random.default_rng(seed)
    records = []
    for i in range(frames):
        t = i / fps
        swing = 20 * math.sin(2 * math.pi * t)
        angles = {"hip_l": 10 + swing, "hip_r": 10 - swing, "knee_l": 30 + swing, "knee_r": 30 - swing,
                  "ankle_l": 0.5 * swing, "ankle_r": -0.5 * swing, "shoulder_l": -swing / 4, "shoulder_r": swing / 4,
                  "elbow_l": 30 + swing / 4, "elbow_r": 30 - swing / 4}
        angles = {name: value + rng.normal(0, 1) for name, value in angles.items()}
        if i == spike_at:
            angles["knee_l"] += 30
            angles["knee_r"] -= 30
        records.append(FrameRecord(i, t, Pose(100 + 50 * t, 150, **angles), 0.1, "tracked", 1))
    return records


def smoothed(records, fps=FPS, cutoff=CUTOFF_HZ):
    smoother = Smoother(fps, cutoff)
    out = [ready for record in records for ready in smoother.add(record)]
    return out + smoother.finish()


def values(records):
    return np.array([[getattr(r.pose, field) for field in FIELDS] for r in records])


def at_once(records, fps=FPS, cutoff=CUTOFF_HZ):
    """Each run's values filtered whole by sosfiltfilt (``None`` rows for frames without a pose)."""
    sos = butter(ORDER, cutoff, fs=fps, output="sos")
    rows, run = [], []

    def close():
        if run:
            rows.extend(sosfiltfilt(sos, values(run), axis=0, padlen=min(15, len(run) - 1)))
            run.clear()

    for record in records:
        if run and not (record.pose is not None and record.index == run[-1].index + 1
                        and record.facing == run[-1].facing and record.seen_whole == run[-1].seen_whole):
            close()
        if record.pose is None:
            rows.append(None)
        else:
            run.append(record)
    close()
    return rows


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 8), st.floats(0.5, 40.0), st.sampled_from([25.0, 30.0, 60.0, 100.0]), st.integers(1, 80),
       st.integers(0, 2**32 - 1))
def test_the_native_lowpass_is_scipys_butter_and_sosfiltfilt(order, cutoff, rate, samples, seed):
    if cutoff >= rate / 2:
        cutoff = rate / 2 * 0.9
    values = np.random.default_rng(seed).normal(0, 20, (samples, 3)).cumsum(axis=0)
    sos = butter(order, cutoff, fs=rate, output="sos")
    want = sosfiltfilt(sos, values, axis=0, padlen=min(3 * (2 * len(sos) + 1), samples - 1))
    assert np.abs(lowpass(values, order, cutoff, rate) - want).max() < 1e-9 * max(1.0, np.abs(values).max())


@pytest.mark.parametrize(("order", "cutoff", "rate", "values"), [
    (0, 6.0, 25.0, np.zeros((5, 1))), (17, 6.0, 25.0, np.zeros((5, 1))), (4, 12.5, 25.0, np.zeros((5, 1))),
    (4, 0.0, 25.0, np.zeros((5, 1))), (4, float("nan"), 25.0, np.zeros((5, 1))), (4, 6.0, 25.0, np.full((5, 1), np.nan)),
])
def test_the_native_lowpass_refuses_what_it_cannot_filter(order, cutoff, rate, values):
    with pytest.raises(InvalidInputError):
        lowpass(values, order, cutoff, rate)


def test_a_long_run_filtered_block_by_block_equals_it_filtered_whole():
    records = walk(4 * BLOCK + 37)
    out = smoothed(records)
    assert [r.index for r in out] == [r.index for r in records]
    assert np.abs(values(out) - np.array(at_once(records))).max() < 1e-6


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(1, 400), st.sampled_from(["pose", "gap", "turn", "cut"])), min_size=1, max_size=6),
       st.sampled_from([25.0, 30.0, 50.0, 100.0]))
def test_runs_split_at_gaps_turns_and_cut_frames_each_equal_their_run_filtered_whole(pieces, fps):
    """Any sequence of runs, broken by frames without a pose, by a turn (the facing changes)
    or by frames where the walker is cut by the border: every record once, in order, its
    status, S and facing kept, each run's values as sosfiltfilt gives them for the run."""
    records, facing, partial = [], 1, False
    for length, kind in pieces:
        facing, partial = (-facing if kind == "turn" else facing), (not partial if kind == "cut" else partial)
        for record in walk(length, fps, seed=len(records)):
            index = len(records)
            if kind == "gap" and record.index < 3:
                records.append(FrameRecord(index, index / fps, None, None, "no person", None))
            else:
                records.append(FrameRecord(index, index / fps, record.pose, 0.2, "recovered", facing, partial))
    out = smoothed(records, fps)
    assert [(r.index, r.status, r.pef, r.facing, r.partial) for r in out] == \
        [(r.index, r.status, r.pef, r.facing, r.partial) for r in records]
    for got, want in zip(out, at_once(records, fps)):
        assert (got.pose is None) == (want is None)
        if want is not None:
            assert np.abs(values([got])[0] - want).max() < 1e-6


def test_a_jump_of_one_frame_is_mostly_removed_and_the_gait_swing_kept_without_lag():
    records = walk(200, spike_at=100)
    out = values(smoothed(records))
    raw = values(records)
    knee = FIELDS.index("knee_l")
    truth = 30 + 20 * np.sin(2 * np.pi * np.arange(200) / FPS)
    assert raw[100, knee] - truth[100] > 27
    assert abs(out[100, knee] - truth[100]) < 16  # halved: at 25 frames/s 6 Hz is half the Nyquist rate
    # away from the spike, closer to the true swing than the raw angles, and not shifted in time
    calm = np.r_[20:90, 110:180]
    # the noise is white, and a 6 Hz low-pass at 25 frames/s passes half its power
    assert np.abs(out[calm, knee] - truth[calm]).mean() < 0.85 * np.abs(raw[calm, knee] - truth[calm]).mean()
    lag = max(range(-3, 4), key=lambda s: np.dot(np.roll(out[calm, knee] - 30, s), truth[calm] - 30))
    assert lag == 0


def test_the_run_held_stays_bounded_however_long_it_is():
    smoother = Smoother(FPS)
    held = 0
    for record in walk(3000):
        smoother.add(record)
        held = max(held, len(smoother._run))
    context = smoother._context
    assert context == 52  # 30 time constants of the slowest mode at 6 Hz, 2.08 s at 25 frames/s
    assert held <= BLOCK + 2 * context


@pytest.mark.parametrize(("fps", "cutoff"), [(25.0, 0.0), (12.5, 6.0), (float("nan"), 6.0)])
def test_no_cutoff_or_one_too_near_half_the_frame_rate_passes_the_records_as_they_are(fps, cutoff):
    records = walk(60)
    smoother = Smoother(fps, cutoff)
    assert not smoother.active
    assert [ready for record in records for ready in smoother.add(record)] == records and smoother.finish() == []


def test_filtered_angles_stay_within_the_joints_range_of_motion():
    """An ankle held at its limit (+35°, the tracker's bound) and dropping away is not filtered
    past it: a Pose beyond the tracker's range is never written."""
    records = [FrameRecord(i, i / FPS, Pose(100, 150, ankle_l=35.0 if i < 30 else -50.0), 0.1, "tracked", 1)
               for i in range(60)]
    ankles = values(smoothed(records))[:, FIELDS.index("ankle_l")]
    assert ankles.max() <= 35.0 and ankles.min() >= -50.0
    assert ankles[:20].min() > 34.0 and ankles[40:].max() < -49.0


def test_the_trackers_results_are_filtered_as_gaitrs_track_writes_them():
    """``gaitrs.smooth_tracked``: a Tracker's results, an uncertain frame and a gap splitting
    the runs, filtered as the records of the same frames are; status, S and facing kept."""
    records = walk(120)
    statuses = ["uncertain" if i == 50 else "tracked" for i in range(120)]
    frames = [TrackedFrame(r.index, None if 80 <= r.index < 83 else r.pose, s, 0.1, 1) for r, s in zip(records, statuses)]
    got = smooth_tracked(frames, FPS)
    want = smoothed([FrameRecord(f.index, f.index / FPS, f.pose, 0.1, f.status, 1) for f in frames])
    assert [(g.index, g.status, g.score, g.direction) for g in got] == [(f.index, f.status, 0.1, 1) for f in frames]
    assert all((g.pose is None) == (w.pose is None) for g, w in zip(got, want))
    assert np.abs(values([g for g in got if g.pose]) - values([w for w in want if w.pose])).max() == 0
    assert np.abs(values([got[50]]) - values([frames[50]])).max() < 1e-9  # a run of one frame is itself


@pytest.mark.parametrize("cutoff", [-1.0, 0.1, 0.49, float("nan"), float("inf")])
def test_a_cut_off_that_would_take_out_the_gait_itself_is_refused(cutoff):
    """Below half a stride rate the filter flattens the gait cycle (and would hold a minute of
    frames): refused with the reason, by the Smoother and by gaitrs track's options."""
    with pytest.raises(InvalidInputError, match="gait cycle itself"):
        Smoother(FPS, cutoff)
    with pytest.raises(InvalidInputError, match="gait cycle itself"):
        TrackOptions(smooth=cutoff)
    assert Smoother(FPS, 0.5).active and not Smoother(FPS, 0.0).active
