"""angles.png: the curves of long videos gathered a chunk at a time into a bounded number of
points that keep each run's extremes, ends and every gap, checked against the whole curve; a
figure kept between videos drawing each as a new figure does."""

import concurrent.futures

import cv2
import numpy as np
import pytest

from gaitrs import Pose, plots
from gaitrs.passes import WalkingPass
from gaitrs.plots import DRAWN_WHOLE, MARGIN, MAX_RUNS, AnglePlot, AngleCurves, Curve, run_width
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


def walk_curves(frames, period, cut, seen_whole=True):
    """The curves of ``frames`` frames of a sine walk of ``period`` frames, the first ``cut`` cut
    by the border, and two passes splitting them (none seen whole unless ``seen_whole``)."""
    curves = AngleCurves()
    for i in range(frames):
        phase = 2 * np.pi * i / period
        pose = None if i % 37 == 36 else Pose(100 + i, 150, hip_l=25 * np.sin(phase), hip_r=-25 * np.sin(phase),
                                               knee_l=30 + 30 * np.cos(phase), knee_r=30 - 30 * np.cos(phase),
                                               elbow_l=float(i % 20))
        status = "uncertain" if not seen_whole else "no person" if pose is None else "tracked"
        curves.add(FrameRecord(i, i / 25, pose, 0.1, status, 1, partial=i < cut))
    half = frames // 2
    passes = [WalkingPass(0, half - 1, 1, 1, 1.0, {"tracked": half}, cut, {}, {}, half),
              WalkingPass(half, frames - 1, -1, -1, 1.0, {"tracked": frames - half}, 0, {}, {}, frames - half)]
    return curves, passes


def nobody(frames):
    """The curves of ``frames`` frames without a person."""
    curves = AngleCurves()
    for i in range(frames):
        curves.add(FrameRecord(i, i / 25, None, None, "no person", None))
    return curves


def test_without_a_pose_the_panels_span_the_records_time_and_a_margin_about_zero(tmp_path):
    plot = AnglePlot()
    plot.draw(tmp_path / "angles.png", *walk_curves(300, 31, 20), 25.0, "before")  # other scales left behind
    plot.draw(tmp_path / "angles.png", nobody(50), [], 25.0, "no one")
    assert all(ax.get_xlim() == (0.0, 49 / 25) and ax.get_ylim() == (-MARGIN, MARGIN) for ax in plot.axes)
    plot.draw(tmp_path / "angles.png", nobody(1), [], 25.0, "one frame, no one")
    assert plot.axes[-1].get_xlim() == (0.0, 1 / 25)


def drawn(plot, path, curves, passes, title):
    plot.draw(path, curves, passes, 25.0, title)
    return cv2.imread(str(path))


def test_a_figure_drawn_again_draws_each_video_as_a_new_one_does(tmp_path):
    """A figure kept between videos (the process's, by plot_angles) must leave nothing of the
    last one: its shading, labels, grid lines, curves, title or scales."""
    videos = [(walk_curves(300, 31, 20), "a: joint angles"), (walk_curves(90, 23, 0), "b"),
              (walk_curves(60, 29, 5, seen_whole=False), "c: no frame seen whole, the scales the curves'"),
              ((nobody(50), []), "d: no one in any frame")]
    new = [drawn(AnglePlot(), tmp_path / f"new{i}.png", *video, title) for i, (video, title) in enumerate(videos)]
    assert all(picture.shape == (1100, 1000, 3) for picture in new)
    assert all(not np.array_equal(new[i], new[i + 1]) for i in range(3))
    kept = AnglePlot()
    for i in (0, 1, 2, 3, 0, 3, 2, 1):
        (curves, passes), title = videos[i]
        again = drawn(kept, tmp_path / "again.png", curves, passes, title)
        assert np.array_equal(again, new[i]), f"video {i} drawn after another differs in {(again != new[i]).any(axis=2).sum()} pixels"


def test_plot_angles_keeps_one_figure_and_draws_from_threads_at_once(tmp_path):
    (curves, passes), other = walk_curves(120, 31, 10), walk_curves(200, 27, 0)
    reference = [drawn(AnglePlot(), tmp_path / f"ref{i}.png", *video, "t") for i, video in enumerate(((curves, passes), other))]
    plots.preload()
    plots.plot_angles(tmp_path / "one.png", curves, passes, 25.0, "t")
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        paths = [tmp_path / f"{i}.png" for i in range(8)]
        list(pool.map(lambda i: plots.plot_angles(paths[i], *(curves, passes) if i % 2 == 0 else other, 25.0, "t"),
                      range(8)))
    for i, path in enumerate(paths):
        assert np.array_equal(cv2.imread(str(path)), reference[i % 2])
    assert np.array_equal(cv2.imread(str(tmp_path / "one.png")), reference[0])
    assert 1 <= plots._free.qsize() <= 4  # one a thread drawing at once, at most
    while plots._free.qsize() > 1:
        plots._free.get_nowait()
    plots.plot_angles(tmp_path / "again.png", curves, passes, 25.0, "t")
    assert plots._free.qsize() == 1


def test_a_figure_whose_plot_failed_is_dropped_and_the_next_plot_is_whole(tmp_path):
    curves, passes = walk_curves(80, 31, 0)
    reference = drawn(AnglePlot(), tmp_path / "reference.png", curves, passes, "t")
    plots.plot_angles(tmp_path / "first.png", curves, passes, 25.0, "t")
    while plots._free.qsize() > 1:
        plots._free.get_nowait()
    with pytest.raises(OSError):
        plots.plot_angles(tmp_path / "no such folder" / "angles.png", curves, passes, 25.0, "t")
    assert plots._free.qsize() == 0 and not (tmp_path / "no such folder").exists()
    plots.plot_angles(tmp_path / "next.png", curves, passes, 25.0, "t")
    assert np.array_equal(cv2.imread(str(tmp_path / "next.png")), reference) and plots._free.qsize() == 1
