"""The tracker on walkers it did not draw (gaitrs.foreign): two short walks, one each way, on
their true masks and the Sobel edges of the masked frames, the body model fitted.

The bounds are this tracker's figures with a margin of about a fifth, the tracker's camera its
own (level at the walker's hips, gaitrs.horizon). A tracker weakened to one pass of the search,
one Algorithm-1 iteration, no polish and a search radius of 1 (``WEAKENED``) was run against
them and fails both walks: on the first its near legs 4.9° (p95 13.8°), on the second its near
arm 6.0° (p95 24.5°) and far legs 5.9°; so does the tracker given the camera of the frames'
size (the horizon at the image's centre) on the second: near legs 5.7°. Measured (renderer 2),
default / weakened (mean, 95th percentile, degrees): walk 16 near legs 2.9, 8.5 / 4.9, 13.8; far
legs 3.5, 9.5 / 4.5, 12.2; near arm 4.1, 8.7 / 4.1, 9.0; far arm 6.2, 13.4 / 5.6, 13.4; pelvis
1.52 / 1.82 px; walk 12 near legs 4.4, 14.5 / 5.2, 17.0; far legs 4.1, 12.4 / 5.9, 16.1; near
arm 3.3, 9.6 / 6.0, 24.5; far arm 4.3, 11.2 / 6.9, 21.7; pelvis 1.78 / 2.06 px. The legs the
wrong way round in no frame of the first, in 2 of the second (0 weakened).
"""

import dataclasses

import numpy as np
import pytest

import gaitrs
from gaitrs import foreign
from gaitrs.accuracy import joint_errors
from gaitrs.edges import edge_map
from gaitrs.posecsv import PoseRow, read_pose_csv

WEAKENED = gaitrs.TrackConfig(passes=1, max_iterations=1, polish_rounds=0, search_radius=1)

GROUPS = {"legs": ("hip", "knee", "ankle"), "arm": ("shoulder", "elbow")}

# seed: (facing, {"near legs": (mean, p95) bound, …}, pelvis bound px, most frames with the legs swapped)
WALKS = {
    16: (+1, {"near legs": (3.5, 10.2), "far legs": (4.2, 11.4), "near arm": (4.9, 10.4), "far arm": (7.4, 16.1)}, 1.9, 1),
    12: (-1, {"near legs": (5.3, 17.4), "far legs": (4.9, 14.9), "near arm": (4.0, 11.5), "far arm": (5.2, 13.4)}, 2.2, 3),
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


def test_a_pass_the_labeller_takes_the_wrong_way_round_is_put_right_by_its_footprints(tmp_path):
    # walk 5 from video, as gaitrs track runs: the gait phase and the image's evidence label her
    # whole pass the wrong way round (91 % of the frames, FLOOR_T set out of reach); her near
    # foot's footprints stand 0.9 px below the far one's as the truth labels them (t 1.6), so
    # the labelled near foot's stand above: 5 % of the frames left swapped, legs 4.8 / 11.2°
    walk = foreign.ForeignWalk.random(5)
    files = foreign.write(tmp_path / "walk", walk)
    result = gaitrs.track_video(files.video, tmp_path / "out", gaitrs.TrackOptions(overlay=False, plot=False))
    found = joint_errors(read_pose_csv(result.files["pose"]), read_pose_csv(files.truth), walk.facing)
    assert found.coverage >= 0.95
    assert found.legs_swapped.mean() <= 0.12, found.legs_swapped.mean()
    assert group(found, "near legs")[0] <= 6.0 and group(found, "far legs")[0] <= 13.5
