"""Walking passes found as the records come (:class:`gaitrs.passes.PassFinder`) against the
same rules applied to the whole sequence at once, and the memory the finder holds."""

from collections import Counter

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from gaitrs import Pose
from gaitrs.passes import MAX_GAP_S, MOVING_SPEED, VELOCITY_WINDOW_S, PassFinder, _describe, find_passes
from gaitrs.results import FrameRecord

FPS, STATURE = 25.0, 100.0


def passes_at_once(records, fps, stature):
    """The passes by the rules of gaitrs.passes applied to whole runs: runs of posed records
    bridging gaps up to MAX_GAP_S, each frame's velocity over the centred window clipped to its
    run's whole frames, split halfway between frames moving opposite ways."""
    max_gap, moving, half = int(round(MAX_GAP_S * fps)), MOVING_SPEED * stature, VELOCITY_WINDOW_S / 2
    posed = [i for i, r in enumerate(records) if r.pose is not None]
    runs = []
    for position in posed:
        if runs and position - runs[-1][1] <= max_gap + 1:
            runs[-1] = (runs[-1][0], position)
        else:
            runs.append((position, position))
    passes = []
    for first, last in runs:
        run = records[first : last + 1]
        whole = [(i, r) for i, r in enumerate(run) if r.pose is not None and not r.partial]
        signs = {}
        if whole:
            times, xs = np.array([r.time_s for _, r in whole]), np.array([r.pose.x for _, r in whole])
            before, after = np.maximum(times - half, times[0]), np.minimum(times + half, times[-1])
            span = after - before
            moved = np.interp(after, times, xs) - np.interp(before, times, xs)
            velocities = np.divide(moved, span, out=np.zeros_like(xs), where=span > 0)
            signs = {i: int(np.sign(v)) if abs(v) >= moving else 0 for (i, _), v in zip(whole, velocities)}
        motions = [(i, signs.get(i, 0)) for i, r in enumerate(run) if r.pose is not None]
        bounds, previous = [0], None
        for position, sign in motions:
            if sign != 0:
                if previous is not None and sign != previous[1]:
                    bounds.append((previous[0] + position + 1) // 2)
                previous = (position, sign)
        bounds.append(len(run))
        for a, b in zip(bounds, bounds[1:]):
            inside = [(position, sign) for position, sign in motions if a <= position < b]
            moving_counts = Counter(sign for _, sign in inside if sign != 0)
            passes.append(_describe(run[inside[0][0] : inside[-1][0] + 1], moving_counts))
    return passes


@st.composite
def walks(draw):
    """A sequence of walks, stands, reversals, gaps and frames cut by the border."""
    records, x, t = [], 200.0, 0
    for _ in range(draw(st.integers(1, 8))):
        speed = draw(st.sampled_from([-4.0, -2.5, -0.2, 0.0, 0.3, 2.5, 4.0]))
        for _ in range(draw(st.integers(1, 40))):
            seen = draw(st.integers(0, 19)) > 1
            x += speed + draw(st.floats(-1.5, 1.5))
            # knee_r follows x, within the knee's valid range (a walk drifting 300 px left left it)
            pose = Pose(x, 150, hip_l=float(t % 30), knee_r=min(max(x / 10, -30.0), 170.0)) if seen else None
            records.append(FrameRecord(t, t / FPS, pose, 0.1, "tracked" if seen else "no person",
                                       draw(st.sampled_from([-1, 1])) if seen else None, seen and draw(st.integers(0, 9)) == 0))
            t += 1
        if draw(st.booleans()):
            for _ in range(draw(st.integers(1, 12))):
                records.append(FrameRecord(t, t / FPS, None, None, "no person", None))
                t += 1
    return records


@settings(max_examples=300, deadline=None)
@given(walks())
def test_passes_found_as_records_come_equal_those_found_over_whole_runs(records):
    assert find_passes(records, FPS, STATURE) == passes_at_once(records, FPS, STATURE)


def test_the_finder_holds_one_pass_not_the_video():
    """Ten crossings back and forth with no gap between them (one run): the finder never holds
    much more than a crossing's frames."""
    finder, held, x = PassFinder(FPS, STATURE), [], 100.0
    for i in range(500):
        x += 4.0 if (i // 50) % 2 == 0 else -4.0
        finder.add(FrameRecord(i, i / FPS, Pose(x, 150), 0.1, "tracked", 1))
        held.append(finder.held)
    passes = finder.finish()
    assert [p.motion for p in passes] == [1, -1] * 5 and passes[0].first == 0 and passes[-1].last == 499
    assert all(abs(p.last - (50 * n + 49)) <= 2 and q.first == p.last + 1 for n, (p, q) in enumerate(zip(passes, passes[1:])))
    assert max(held) <= 50 + VELOCITY_WINDOW_S / 2 * FPS + 2
