"""The foreign-body world: walkers drawn without the tracker's model, and their truth."""

from __future__ import annotations

import dataclasses
import json

import cv2
import numpy as np
import pytest

from gaitrs import InvalidInputError, gait_cycles
from gaitrs.foreign import ForeignWalk, render, write
from gaitrs.foreign.anthropometry import Body
from gaitrs.foreign.clothes import Outfit, dress
from gaitrs.foreign.kinematics import View, pose_track
from gaitrs.foreign.paint import paint
from gaitrs.posecsv import read_pose_csv


def _phi(vector: np.ndarray, facing: int) -> float:
    """A segment's angle from straight down, + toward the facing (method.md §7)."""
    return float(np.degrees(np.arctan2(facing * vector[0], vector[1])))


def _cycle(frames: int = 30) -> tuple[np.ndarray, np.ndarray]:
    angles = gait_cycles.load("cgm23").angles(np.arange(frames) / 25.0 * 0.9)
    return angles, np.full(frames, 3.0)


@pytest.fixture(scope="module")
def walk_frames():
    walk = ForeignWalk(seed=7, motion="cmu_35_01", facing=-1, stature=170, seconds=2.4, depth=0.04)
    return walk, list(render(walk))


def test_pose_is_the_midpoint_of_the_hips_drawn_and_the_angles_driven(walk_frames):
    walk, frames = walk_frames
    driven = walk.angles().angles
    for frame in frames:
        joints = frame.skeleton.joints
        assert np.allclose([frame.pose.x, frame.pose.y], (joints["hip_l"] + joints["hip_r"]) / 2, atol=1e-9)
        assert np.allclose(list(frame.pose.to_dict().values())[2:], driven[frame.index], atol=1e-9)


def test_angles_measured_on_the_drawn_joints_are_the_angles_driven(walk_frames):
    walk, frames = walk_frames
    driven = walk.angles().angles
    for frame in frames:
        j, f = frame.skeleton.joints, walk.facing
        for i, s in enumerate("lr"):
            thigh, shank = _phi(j[f"knee_{s}"] - j[f"hip_{s}"], f), _phi(j[f"ankle_{s}"] - j[f"knee_{s}"], f)
            upper, fore = _phi(j[f"elbow_{s}"] - j[f"shoulder_{s}"], f), _phi(j[f"wrist_{s}"] - j[f"elbow_{s}"], f)
            measured = [thigh, thigh - shank, upper, fore - upper]
            expected = driven[frame.index, [3 * i, 3 * i + 1, 6 + 2 * i, 7 + 2 * i]]
            assert np.allclose(measured, expected, atol=1e-6)


def test_near_and_far_hips_differ_as_a_lens_makes_them_and_the_far_leg_is_smaller(walk_frames):
    walk, frames = walk_frames
    view = walk.view()
    for frame in frames:
        joints = frame.skeleton.joints
        gap = np.hypot(*(joints["hip_l"] - joints["hip_r"]))
        off_centre = np.hypot(*(joints["pelvis"] - view.centre))
        rotation = 0.12 * walk.resolved().body.hip_separation  # the pelvis turns up to ~6 degrees
        assert 0.05 < gap < walk.depth * off_centre + rotation + 0.5  # the far hip nearer the centre
    assert min(np.hypot(*(fr.skeleton.joints["hip_l"] - fr.skeleton.joints["hip_r"])) for fr in frames) < 2.5
    scale = frames[0].skeleton.scale  # facing -1: the left side is near
    assert scale["leg_l"] / scale["leg_r"] == pytest.approx(1.0 + walk.depth, rel=0.01)


def test_mask_is_one_region_as_tall_as_the_person(walk_frames):
    walk, frames = walk_frames
    for frame in frames:
        if frame.status != "visible":
            continue
        count, _ = cv2.connectedComponents(frame.mask)
        assert count == 2  # the background and one person
        rows = np.nonzero(frame.mask.any(axis=1))[0]
        assert abs((rows[-1] - rows[0] + 1) / walk.stature - 1.0) < 0.05


def test_stance_foot_does_not_slide():
    angles, trunk = _cycle(60)
    body = Body.draw(np.random.default_rng(3), 180.0)
    view = View(270.0, (191.5, 160.0), body.hip_separation / 0.03)
    for facing in (1, -1):
        track = pose_track(body, angles, trunk, facing, view, 190.0)
        floor = {s: max(sk.joints[f"sole_{s}"][:, 1].max() for sk in track) for s in "lr"}
        gap = [{s: floor[s] - sk.joints[f"sole_{s}"][:, 1].max() for s in "lr"} for sk in track]
        stance = [min(g, key=g.get) for g in gap]
        checked = 0
        for t in range(1, len(track)):
            side = stance[t]
            if stance[t - 1] != side:
                continue
            now, before = track[t].joints[f"sole_{side}"], track[t - 1].joints[f"sole_{side}"]
            contact = int(np.argmax(now[:, 1]))
            assert np.hypot(*(now[contact] - before[contact])) < 1.0
            checked += 1
        assert checked > 40
        pelvis = np.array([sk.joints["pelvis"][0] for sk in track])
        assert facing * (pelvis[-1] - pelvis[0]) > 0.5 * 180  # it walks: over half a stature in 2.4 s


def test_a_trunk_leaning_forward_carries_the_neck_and_head_ahead_of_the_pelvis():
    # The lean's sign (+ forward, method.md's "forward" = the facing): drawn backward once, so
    # that the real recordings' shoulders, a few degrees behind the hips, came out in front.
    angles, _ = _cycle(3)
    body = Body.draw(np.random.default_rng(6), 170.0)
    view = View(270.0, (191.5, 160.0), 2000.0)
    for facing in (1, -1):
        for lean in (8.0, -8.0):
            sk = pose_track(body, angles, np.full(3, lean), facing, view, 190.0)[0]
            neck, pelvis, head = sk.joints["neck"], sk.joints["pelvis"], sk.joints["head"]
            ahead = facing * (neck[0] - pelvis[0])
            assert ahead == pytest.approx(np.sin(np.radians(lean)) * body.trunk, abs=0.5)
            assert neck[1] < pelvis[1]  # up the image
            # the head is carried 8 degrees further forward than the trunk
            assert facing * (head[0] - neck[0]) > np.sin(np.radians(lean)) * (head[1] - neck[1]) * -1 - 0.5


def test_the_near_leg_is_painted_over_the_far_leg():
    angles, trunk = _cycle(25)
    body = Body.draw(np.random.default_rng(4), 180.0)
    outfit = dataclasses.replace(Outfit.draw(np.random.default_rng(4)), lower="trousers", coat=None, bag="none",
                                 far_shade=0.5, texture=0.0, lower_colour=(200.0, 100.0, 50.0))
    for facing in (1, -1):
        for sk in pose_track(body, angles, trunk, facing, View(270.0, (191.5, 160.0), 2000.0), 190.0):
            painted = paint(dress(outfit, body, sk), 384, 288, sk.joints["pelvis"])
            x, y = np.rint(sk.joints[f"knee_{sk.near}"]).astype(int)
            assert np.allclose(painted.colour[y, x], outfit.lower_colour, atol=1.0)


def test_facings_mirror():
    angles, trunk = _cycle(12)
    swapped = angles[:, [3, 4, 5, 0, 1, 2, 8, 9, 6, 7]]
    body = Body.draw(np.random.default_rng(5), 160.0, "female", 0.5)
    outfit = Outfit.draw(np.random.default_rng(5), "female")
    width = 384
    view = View(270.0, ((width - 1) / 2, 150.0), 1500.0)
    right = pose_track(body, angles, trunk, 1, view, 120.0)
    left = pose_track(body, swapped, trunk, -1, view, width - 1 - 120.0)
    for a, b in zip(right, left):
        for name, point in a.joints.items():
            other = name[:-1] + {"l": "r", "r": "l"}[name[-1]] if name[-2:] in ("_l", "_r") else name
            assert np.allclose(point[..., 0], width - 1 - b.joints[other][..., 0], atol=1e-9)
            assert np.allclose(point[..., 1], b.joints[other][..., 1], atol=1e-9)
        mask_a = paint(dress(outfit, body, a), width, 288, a.joints["pelvis"]).mask
        mask_b = paint(dress(outfit, body, b), width, 288, b.joints["pelvis"]).mask
        differ = np.count_nonzero(mask_a != mask_b[:, ::-1])
        assert differ <= 0.02 * np.count_nonzero(mask_a)


def test_same_seed_same_walk_other_seed_other_walk():
    walk = ForeignWalk.random(11)
    assert walk == ForeignWalk.random(11)
    first = [next(render(dataclasses.replace(walk, seconds=0.2))) for _ in range(2)]
    assert np.array_equal(first[0].image, first[1].image) and first[0].pose == first[1].pose
    other = next(render(dataclasses.replace(ForeignWalk.random(12), seconds=0.2)))
    assert other.image.shape != first[0].image.shape or not np.array_equal(other.image, first[0].image)


def test_random_walks_vary_and_start_inside():
    walks = [ForeignWalk.random(seed) for seed in range(12)]
    assert {w.facing for w in walks} == {1, -1}
    assert all(2.0 <= w.seconds <= 4.0 and 120 <= w.stature <= 220 for w in walks)
    resolved = [w.resolved() for w in walks]
    assert any(r.outfit.lower == "skirt" or r.outfit.coat is not None for r in resolved)
    walk = next(w for w in walks if not w.entering)
    assert next(render(walk)).status == "visible"


def test_body_proportions_stay_within_two_sd():
    rng = np.random.default_rng(0)
    bodies = [Body.draw(rng, 170.0, sex, build) for sex in ("female", "male") for build in np.linspace(-1, 1, 40)]
    for b in bodies:
        assert b.ankle_height + b.shank + b.thigh + b.trunk + b.neck + b.head == pytest.approx(170.0)
        assert 0.152 - 0.012 <= b.foot / 170.0 <= 0.152 + 0.012
        assert 0.186 - 0.014 <= b.upper_arm / 170.0 <= 0.186 + 0.014
    thighs = [b.thigh / b.stature for b in bodies]
    bellies = [b.belly for b in bodies]
    assert 0.22 < min(thighs) < max(thighs) < 0.27 and max(bellies) > 1.5 * min(bellies)


@pytest.mark.parametrize(
    "change",
    [{"facing": 0}, {"stature": 400.0}, {"motion": "nobody"}, {"motion": "cycle:nobody"}, {"fps": 0.0},
     {"seconds": -1.0}, {"sex": "robot"}, {"size": (8, 8)}, {"depth": float("nan")}],
)
def test_bad_walks_are_refused(change):
    with pytest.raises(InvalidInputError):
        ForeignWalk(seed=0, **change)


def test_bad_inputs_are_refused(tmp_path):
    body = Body.draw(np.random.default_rng(0), 180.0)
    view = View(270.0, (190.0, 150.0), 2000.0)
    with pytest.raises(InvalidInputError, match="shape"):
        pose_track(body, np.zeros((5, 9)), np.zeros(5), 1, view, 0.0)
    with pytest.raises(InvalidInputError, match="finite"):
        pose_track(body, np.full((5, 10), np.nan), np.zeros(5), 1, view, 0.0)
    with pytest.raises(InvalidInputError, match="build"):
        Body.draw(np.random.default_rng(0), 180.0, "male", 3.0)
    with pytest.raises(InvalidInputError, match="video"):
        write(tmp_path, ForeignWalk(seed=0, seconds=0.1), "walk.gif")


def test_written_files_are_complete_and_reproduce_the_walk(tmp_path):
    walk = ForeignWalk(seed=2, motion="cycle:schwartz2008_free", seconds=0.4, low_contrast=True, entering=True)
    files = write(tmp_path, walk)
    rows = read_pose_csv(files.truth)
    frames = list(render(walk))
    assert files.frames == len(rows) == len(frames) == 10
    for row, frame in zip(rows, frames):
        assert row.status == frame.status
        assert np.allclose(list(row.pose.to_dict().values()), list(frame.pose.to_dict().values()), atol=1e-3)
    assert frames[0].status == "partial"
    masks = sorted(files.masks.glob("*.png"))
    assert [m.name for m in masks] == [f"{i:06d}.png" for i in range(10)]
    assert np.array_equal(cv2.imread(str(masks[3]), cv2.IMREAD_GRAYSCALE), frames[3].mask)
    video = cv2.VideoCapture(str(files.video))
    count = 0
    while video.read()[0]:
        count += 1
    assert count == 10
    described = json.loads(files.description.read_text())
    again = ForeignWalk.from_dict(described["walk"])
    assert again == walk.resolved()
    assert np.array_equal(next(render(again)).image, frames[0].image)
    assert not [p for p in tmp_path.rglob(".*")]  # no temporary file left behind
