"""The tracker on walkers it did not draw (gaitrs.foreign): two short walks, one each way, on
their true masks and the Sobel edges of the masked frames, the body model fitted.

The bounds are this tracker's figures with a margin of about a fifth. A tracker weakened to one
pass of the search, one Algorithm-1 iteration, no polish and a search radius of 1
(``WEAKENED``) was run against them and fails both walks: on the first its near legs 5.0°
(p95 14.9°), on the second its far legs' p95 17.9° and near arm 4.2° (p95 11.7°). Measured
(renderer 2, the trunk's lean drawn the right way), default / weakened (mean, 95th percentile,
degrees): walk 16 near legs 2.8, 8.2 / 5.0, 14.9; far legs 3.9, 10.8 / 4.7, 12.1; near arm
3.3, 7.5 / 3.6, 10.6; far arm 5.9, 13.7 / 5.5, 12.1; pelvis 1.61 / 1.78 px; walk 12 near legs
6.2, 17.8 / 6.1, 18.7; far legs 4.5, 12.6 / 5.4, 17.9; near arm 3.1, 8.8 / 4.2, 11.7; far arm
4.0, 10.9 / 4.9, 12.1; pelvis 1.88 / 2.09 px. No frame of either has the legs the wrong way
round, weakened or not (the gait phase puts them right, gaitrs.identity).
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
    16: (+1, {"near legs": (3.4, 10.0), "far legs": (4.7, 13.0), "near arm": (4.0, 9.0), "far arm": (7.0, 16.5)}, 2.0, 1),
    12: (-1, {"near legs": (7.4, 21.0), "far legs": (5.4, 15.0), "near arm": (3.7, 10.5), "far arm": (4.8, 13.0)}, 2.3, 1),
}


def errors(seed: int, config: gaitrs.TrackConfig | None = None) -> tuple[foreign.ForeignWalk, object]:
    """Walk ``seed`` cut to 2.4 s, tracked on its true masks; its walk and errors."""
    walk = foreign.ForeignWalk.random(seed)
    walk = dataclasses.replace(walk, seconds=min(2.4, walk.seconds))
    shots = list(foreign.render(walk))
    tracker = gaitrs.Tracker(camera=gaitrs.Camera(*walk.size), config=config)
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
