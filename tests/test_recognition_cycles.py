"""Gait cycles from the angle curves: period, events, resampling and gait parameters."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gaitrs import InvalidInputError, Pose
from gaitrs.posecsv import PoseRow
from gaitrs.recognition import cycle_events, gait_parameters, period, resample_cycles
from gaitrs.recognition.passes import split_passes
from gaitrs.recognition.slips import bridge, slipped_frames


def hips(times, cycle_s, phase=0.0, amplitude=22.0, noise=0.0, seed=0):
    """Thigh angles of a walker whose legs swing in anti-phase, the right leading by ``phase``."""
    rng = np.random.default_rng(seed)
    arg = 2 * np.pi * (times / cycle_s + phase)
    hip_r = 10 + amplitude * np.sin(arg) + 3 * np.sin(2 * arg) + rng.normal(0, noise, times.size)
    hip_l = 10 + amplitude * np.sin(arg + np.pi) + 3 * np.sin(2 * arg) + rng.normal(0, noise, times.size)
    return hip_l, hip_r


@settings(max_examples=40, deadline=None)
@given(cycle_s=st.floats(0.8, 1.6), fps=st.sampled_from([25.0, 30.0, 50.0]), phase=st.floats(0, 1),
       noise=st.floats(0, 1.5), seed=st.integers(0, 1000))
def test_the_events_are_one_period_apart_and_the_period_is_found(cycle_s, fps, phase, noise, seed):
    times = np.arange(int(4.5 * cycle_s * fps)) / fps
    hip_l, hip_r = hips(times, cycle_s, phase, noise=noise, seed=seed)
    assert period(times, hip_r - hip_l) == pytest.approx(cycle_s, rel=0.03)
    events = cycle_events(times, hip_l, hip_r)
    assert len(events) in (4, 5)
    # a crossing moves by the noise of hip_r − hip_l (√2 × noise) over its slope (2π × 44° per
    # cycle): a cycle's duration, the difference of two crossings, by 2 × noise / slope (SD)
    jitter = 2 * noise / (2 * np.pi * 44 / cycle_s)
    assert np.diff(events) == pytest.approx(np.full(len(events) - 1, cycle_s), abs=0.25 / fps + 0.02 + 5 * jitter)


def test_every_cycle_starts_at_the_same_phase():
    times = np.arange(200) / 25.0
    hip_l, hip_r = hips(times, 1.1, phase=0.3)
    events = cycle_events(times, hip_l, hip_r)
    # hip_r − hip_l = 44 sin(arg) passes zero going up at whole turns of arg (to 0.5 % of a cycle:
    # the mean over a window of 7.3 cycles is not quite 0, and frames are linearly interpolated)
    assert ((events / 1.1 + 0.3) % 1.0 + 0.5) % 1.0 - 0.5 == pytest.approx(np.zeros(len(events)), abs=5e-3)


def test_cycles_are_resampled_phase_aligned_and_shifted_walkers_agree():
    times = np.arange(150) / 25.0
    curves = []
    for phase in (0.0, 0.37):
        hip_l, hip_r = hips(times, 1.2, phase)
        curve = np.stack([hip_l, hip_r], axis=1)
        events = cycle_events(times, hip_l, hip_r)
        curves.append(resample_cycles(times, curve, events, 64))
    assert curves[0].shape[1:] == (64, 2) and curves[0].shape[0] >= 3
    assert curves[0].mean(axis=0) == pytest.approx(curves[1].mean(axis=0), abs=0.5)


def test_gait_parameters_give_cadence_duration_and_stride():
    times = np.arange(150) / 25.0
    hip_l, hip_r = hips(times, 1.25)
    events = cycle_events(times, hip_l, hip_r)
    x = 400 - 90.0 * times  # walking left at 90 px/s
    found = gait_parameters(times, x, events, scale_m_per_px=0.01)
    assert found.cycles == len(events) - 1
    assert found.cycle_s == pytest.approx(1.25, abs=0.005)
    assert found.cadence == pytest.approx(96.0, abs=0.5)
    assert found.stride_px == pytest.approx(112.5, abs=0.6)
    assert found.stride_m == pytest.approx(1.125, abs=0.006)
    assert gait_parameters(times, x, events).stride_m is None
    assert gait_parameters(times, x, events[:1]) is None


def test_a_stop_is_not_a_cycle():
    times = np.arange(200) / 25.0
    hip_l, hip_r = hips(times, 1.0)
    still = (times > 3.2) & (times < 5.0)
    hip_l[still], hip_r[still] = hip_l[still].mean(), hip_r[still].mean() - 0.01
    events = cycle_events(times, hip_l, hip_r)
    assert resample_cycles(times, hip_r, events).shape[0] == len(events) - 2


def test_a_pass_ends_where_no_person_is_seen():
    rows = [PoseRow(i, i / 25, None if i in (20, 21) else Pose(x=100.0 + i, y=50.0, hip_r=float(i)), None, "")
            for i in range(40)]
    passes = split_passes(rows)
    assert [len(p.times) for p in passes] == [20, 18]
    assert passes[1].x[0] == 122.0 and passes[1].angles[0, 2] == 22.0


@pytest.mark.parametrize("times, hip", [
    (np.array([0.0, 0.04, np.nan]), np.zeros(3)),
    (np.arange(5.0), np.array([0, 1, np.nan, 1, 0])),
    (np.arange(5.0), np.zeros(4)),
    (np.array([0.0, 0.1, 0.1, 0.2]), np.zeros(4)),
])
def test_bad_curves_are_refused(times, hip):
    with pytest.raises(InvalidInputError):
        cycle_events(times, hip, hip)
    with pytest.raises(InvalidInputError):
        gait_parameters(times, hip, np.array([0.0, 1.0]))


def test_a_bad_scale_is_refused():
    with pytest.raises(InvalidInputError, match="metres per pixel"):
        gait_parameters(np.arange(3.0), np.arange(3.0), np.array([0.0, 1.0]), scale_m_per_px=-1.0)


def test_a_few_swapped_frames_are_found_and_bridged():
    times = np.arange(110) / 25.0
    hip_l, hip_r = hips(times, 1.1, noise=1.0, seed=3)
    clean = np.stack([hip_l, hip_r], axis=1)
    swapped = clean.copy()
    swapped[40:44] = swapped[40:44, ::-1]  # the legs confused for four frames
    found = slipped_frames(times, swapped, 1.1)
    assert np.flatnonzero(found).tolist() == [i for i in range(40, 44) if abs(clean[i, 0] - clean[i, 1]) > 10]
    error = np.abs(bridge(times, swapped, found, 1.1) - clean).max(axis=1)
    # a swapped frame where the thighs are less than 10° apart is not found, and no worse than that
    assert error[found].max() < 3.5 and error.max() < 10.0 and np.all(error[:40] == 0) and np.all(error[44:] == 0)


@settings(max_examples=25, deadline=None)
@given(cycle_s=st.floats(0.9, 1.4), noise=st.floats(0, 2.0), seed=st.integers(0, 1000))
def test_clean_tracking_has_no_slips(cycle_s, noise, seed):
    times = np.arange(100) / 25.0
    curves = np.stack(hips(times, cycle_s, noise=noise, seed=seed), axis=1)
    assert not slipped_frames(times, curves, cycle_s).any()
    assert bridge(times, curves, np.zeros(100, bool), cycle_s) == pytest.approx(curves)


def test_the_period_of_several_curves_outvotes_one_that_misleads():
    # three curves at the walker's period 1.4 s; the fourth, a joint confused for a while, swings
    # twice as fast (period 0.7 s, which also peaks at 1.4 s): alone it gives 0.7, together 1.4
    times = np.arange(150) / 25.0
    arg = 2 * np.pi * times / 1.4
    curves = np.stack([20 * np.sin(arg), 30 * np.sin(arg + 1) + 10 * np.sin(2 * arg), 20 * np.sin(arg + np.pi),
                       25 * np.sin(2 * arg)], axis=1)
    assert period(times, curves[:, 3]) == pytest.approx(0.7, rel=0.02)
    assert period(times, curves) == pytest.approx(1.4, rel=0.02)
    assert period(times, curves[:, :1]) == pytest.approx(period(times, curves[:, 0]))


def test_a_pass_is_cut_at_the_period_of_all_its_curves(tmp_path):
    from gaitrs.recognition.passes import pass_cycles, pass_period

    times = np.arange(140) / 25.0
    hip_l, hip_r = hips(times, 1.2)
    knee_l, knee_r = 30 + 25 * np.sin(2 * np.pi * times / 1.2 + 2), 30 + 25 * np.sin(2 * np.pi * times / 1.2 + 5)
    rows = [PoseRow(i, t, Pose(x=100.0 + 80 * t, y=50.0, hip_l=a, knee_l=b, hip_r=c, knee_r=d), None, "tracked")
            for i, (t, a, b, c, d) in enumerate(zip(times, hip_l, knee_l, hip_r, knee_r))]
    (walk,) = split_passes(rows)
    assert pass_period(walk) == pytest.approx(1.2, rel=0.01)
    cycles, found = pass_cycles(walk)
    assert cycles.shape == (found.cycles, 64, 4) and found.cycles >= 3
    assert found.cycle_s == pytest.approx(1.2, abs=0.01) and found.stride_px == pytest.approx(96.0, rel=0.01)
