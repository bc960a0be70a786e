"""The tracker on walkers it did not draw (gaitrs.foreign): two short walks, one each way, on
their true masks and the Sobel edges of the masked frames, the body model fitted.

The bounds are this tracker's figures with a margin of about a fifth, the tracker's camera its
own (level at the walker's hips, gaitrs.horizon). A tracker weakened to one pass of the search,
one Algorithm-1 iteration, no polish and a search radius of 1 (``WEAKENED``) was run against
them and fails both walks: on the first its near legs 5.1° (p95 14.0°), on the second its near
arm 6.4° (p95 24.4°); so does the tracker given the camera of the frames' size (the horizon at
the image's centre) on the second: near legs 6.2° (p95 17.8°). Measured (renderer 2), default /
weakened (mean, 95th percentile, degrees): walk 16 near legs 2.9, 8.0 / 5.1, 14.0; far legs
3.3, 9.1 / 4.5, 12.9; near arm 3.4, 7.3 / 3.8, 10.1; far arm 5.7, 12.8 / 5.5, 14.0; pelvis 1.53 /
1.86 px; walk 12 near legs 4.3, 13.9 / 4.8, 17.1; far legs 3.9, 12.9 / 5.2, 14.7; near arm 3.1,
7.1 / 6.4, 24.4; far arm 4.3, 10.8 / 6.5, 17.3; pelvis 1.73 / 2.09 px. The legs the wrong way
round in no frame of the first, in 2 of the second (0 weakened).
"""

import dataclasses

import numpy as np
import pytest

import gaitrs
from gaitrs import foreign
from gaitrs.accuracy import joint_errors
from gaitrs.edges import edge_map
from gaitrs.posecsv import PoseRow

WEAKENED = gaitrs.TrackConfig(passes=1, max_iterations=1, polish_rounds=0, search_radius=1)

GROUPS = {"legs": ("hip", "knee", "ankle"), "arm": ("shoulder", "elbow")}

# seed: (facing, {"near legs": (mean, p95) bound, …}, pelvis bound px, most frames with the legs swapped)
WALKS = {
    16: (+1, {"near legs": (3.5, 9.6), "far legs": (4.0, 11.0), "near arm": (4.1, 8.8), "far arm": (6.8, 15.4)}, 1.9, 1),
    12: (-1, {"near legs": (5.2, 16.7), "far legs": (4.7, 15.5), "near arm": (3.7, 8.5), "far arm": (5.2, 13.0)}, 2.1, 3),
}


def errors(seed: int, config: gaitrs.TrackConfig | None = None) -> tuple[foreign.ForeignWalk, object]:
    """Walk ``seed`` cut to 2.4 s, tracked on its true masks; its walk and errors."""
    walk = foreign.ForeignWalk.random(seed)
    walk = dataclasses.replace(walk, seconds=min(2.4, walk.seconds))
    shots = list(foreign.render(walk))
    tracker = gaitrs.Tracker(config=config)  # its own camera, level at her hips (gaitrs.horizon)
    tracked = list(tracker.track([(shot.mask, edge_map(shot.mask, shot.image)) for shot in shots]))
    rows = [PoseRow(t.index, shot.time_s, t.pose, t.score, t.status) for t, shot in zip(tracked, shots)]
    truth = [PoseRow(shot.index, shot.time_s, shot.pose, None, shot.status) for shot in shots]
    return walk, joint_errors(rows, truth, walk.facing)


def group(found, name: str) -> tuple[float, float]:
    """A joint group's mean absolute error and 95th percentile, degrees."""
    side, limbs = name.split()
    values = np.concatenate([getattr(found, side)[joint] for joint in GROUPS[limbs]])
    return float(values.mean()), float(np.percentile(values, 95))


@pytest.mark.parametrize("seed", sorted(WALKS))
def test_a_foreign_walker_is_tracked_per_joint_group_within_bounds(seed):
    facing, bounds, pelvis, swapped = WALKS[seed]
    walk, found = errors(seed)
    assert walk.facing == facing and found.frames >= 55 and found.coverage == 1.0
    for name, (mean, p95) in bounds.items():
        got = group(found, name)
        assert got[0] <= mean and got[1] <= p95, (name, got)
    assert found.pelvis.mean() <= pelvis
    assert found.legs_swapped.sum() <= swapped, np.flatnonzero(found.legs_swapped)
