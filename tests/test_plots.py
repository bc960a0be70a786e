"""angles.png's curves of long videos: gathered a chunk at a time into a bounded number of points
that keep each run's extremes, ends and every gap, checked against the whole curve."""

import numpy as np
import pytest

from gaitrs import Pose
from gaitrs.plots import DRAWN_WHOLE, MAX_RUNS, AngleCurves, Curve, run_width
from gaitrs.results import FrameRecord


def gathered(values, chunks, rng):
    """A :class:`Curve` given ``values`` (times = positions / 25) in chunks of random sizes
    up to ``chunks``."""
    curve, start = Curve(), 0
    while start < len(values):
        stop = min(len(values), start + int(rng.integers(1, chunks + 1)))
        curve.extend(np.arange(start, stop) / 25, values[start:stop])
        start = stop
    return curve


@pytest.mark.parametrize("count", [1, DRAWN_WHOLE])
def test_curves_up_to_drawn_whole_keep_every_frame(count):
    values = np.arange(count, dtype=float)
    values[::7] = np.nan
    curve = gathered(values, 300, np.random.default_rng(count))
    assert np.array_equal(curve.values, values, equal_nan=True) and np.array_equal(curve.times, np.arange(count) / 25)


@pytest.mark.parametrize("count", [DRAWN_WHOLE + 1, 20_000, 54_321])
@pytest.mark.parametrize("chunks", [1_000, 60_000])
def test_a_long_curve_keeps_each_runs_extremes_ends_and_gaps(count, chunks):
    rng = np.random.default_rng(count)
    values = np.cumsum(rng.normal(0, 3, count))
    for start in rng.integers(0, count - 40, 25):  # gaps of 1–40 frames, as when no one is seen
        values[start : start + rng.integers(1, 41)] = np.nan
    curve = gathered(values, chunks, rng)
    kept = np.rint(curve.times * 25).astype(int)
    assert np.array_equal(curve.values, values[kept], equal_nan=True)
    width = run_width(count)
    assert width > 1 and -(-count // width) <= MAX_RUNS and -(-count // (width // 2)) > MAX_RUNS
    assert np.all(np.diff(kept) > 0) and len(kept) <= 5 * MAX_RUNS
    for run in range(-(-count // width)):
        whole, drawn = values[run * width : (run + 1) * width], values[kept[(kept // width) == run]]
        if np.isnan(whole).all():
            assert drawn.size > 0 and np.isnan(drawn).all()
            continue
        assert np.nanmin(drawn) == np.nanmin(whole) and np.nanmax(drawn) == np.nanmax(whole)
        assert np.isnan(drawn).any() == np.isnan(whole).any()  # a gap is never bridged across runs
        posed = np.flatnonzero(~np.isnan(whole)) + run * width
        assert posed[0] in kept and posed[-1] in kept


def test_angle_curves_split_frames_seen_whole_from_the_rest_and_scale_by_the_first():
    curves = AngleCurves()
    for i in range(30):
        pose = None if i % 10 == 9 else Pose(100, 150, knee_l=float(i), knee_r=-float(i))
        status = "no person" if pose is None else "uncertain" if i == 28 else "tracked"
        curves.add(FrameRecord(i, i / 25, pose, 0.1, status, -1, partial=i < 5))
    curves.flush()
    whole, cut = curves.curves["knee_l", False], curves.curves["knee_l", True]
    assert np.array_equal(cut.values, [0, 1, 2, 3, 4] + [np.nan] * 23 + [28, np.nan], equal_nan=True)
    assert np.isnan(whole.values[[0, 4, 9, 19, 28, 29]]).all() and whole.values[27] == 27
    assert curves.limits("knee") == (-27 - 10, 27 + 10) and curves.limits("hip") == (-10, 10)
    assert AngleCurves().limits("knee") is None
