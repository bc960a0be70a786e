"""angles.png's curves of long videos: drawn from a bounded number of points that keep each
run's extremes and every gap, against the whole curve."""

import numpy as np
import pytest

from gaitrs.plots import MAX_RUNS, _reduced


@pytest.mark.parametrize("count", [1, 4 * MAX_RUNS])
def test_curves_up_to_four_points_a_run_are_drawn_whole(count):
    assert np.array_equal(_reduced(np.arange(count, dtype=float)), np.arange(count))


@pytest.mark.parametrize("count", [4 * MAX_RUNS + 1, 20_000, 54_321])
def test_a_long_curve_keeps_each_runs_extremes_ends_and_gaps(count):
    rng = np.random.default_rng(count)
    values = np.cumsum(rng.normal(0, 3, count))
    for start in rng.integers(0, count - 40, 25):  # gaps of 1–40 frames, as when no one is seen
        values[start : start + rng.integers(1, 41)] = np.nan
    kept = _reduced(values)
    assert np.all(np.diff(kept) > 0) and kept[0] >= 0 and kept[-1] < count
    assert len(kept) <= 5 * MAX_RUNS
    width = -(-count // MAX_RUNS)
    for run in range(-(-count // width)):
        whole, drawn = values[run * width : (run + 1) * width], values[kept[(kept // width) == run]]
        if np.isnan(whole).all():
            assert drawn.size > 0 and np.isnan(drawn).all()
            continue
        assert np.nanmin(drawn) == np.nanmin(whole) and np.nanmax(drawn) == np.nanmax(whole)
        assert np.isnan(drawn).any() == np.isnan(whole).any()  # a gap is never bridged across runs
        posed = np.flatnonzero(~np.isnan(whole)) + run * width
        assert posed[0] in kept and posed[-1] in kept
