"""Loss and recovery: ``gaitrs track``'s pipeline (track_video) on synthetic walks with a
disturbance and known truth (gaitrs.disturbances): every frame it could not see is marked, and it
is back within a few frames of the disturbance's end. These are benchmarks/recovery.py's walks (seed 0 or 1),
the poses as fitted (``smooth=0``: the tracker's recovery, not the low-pass's spreading of it); the
bounds leave a margin over what it measured on seeds 0–3 (in brackets)."""

import dataclasses

import cv2
import numpy as np
import pytest

import gaitrs
from gaitrs import disturbances, synth
from gaitrs.blobs import Blob, Trail, select_walker
from gaitrs.edges import edge_map
from gaitrs.pipeline import TrackOptions, track_video
from gaitrs.posecsv import read_pose_csv

NOT_SEEN = {"uncertain", "no person", "too small", "no view"}


def walk(kind: str, seed: int) -> disturbances.Disturbance:
    """benchmarks/recovery.py's walk of ``kind`` for ``seed`` (odd seeds walk right to left)."""
    walker = dataclasses.replace(disturbances.WALKER, phase=(0.37 * seed) % 1.0, direction=1 if seed % 2 == 0 else -1)
    scene = dataclasses.replace(disturbances.SCENE, seed=disturbances.SCENE.seed + seed)
    return disturbances.Disturbance(kind, at=45 if kind == "exit" else 60, walker=walker, scene=scene)


@pytest.fixture(scope="module")
def tracked(tmp_path_factory):
    """Each walk tracked once: (shots, pose.csv's rows, the assessment)."""
    done = {}

    def run(kind: str, seed: int = 0):
        if (kind, seed) not in done:
            disturbance = walk(kind, seed)
            folder = tmp_path_factory.mktemp(kind)
            shots = disturbances.write(folder, disturbance)
            track_video(folder / "walk.mp4", folder / "out", TrackOptions(smooth=0))
            rows = read_pose_csv(folder / "out" / "pose.csv")
            done[kind, seed] = shots, rows, disturbances.assess(disturbance, shots, rows)
        return done[kind, seed]

    return run


def found_again(result: disturbances.Recovery, frames: int, legs: int) -> None:
    """The walker is found again within ``frames`` of the disturbance's end, her legs right
    again within ``legs``."""
    assert result.recovery is not None and result.recovery <= frames, result
    assert result.legs is not None and result.legs <= legs, result


def settled(result: disturbances.Recovery, degrees: float = 4.0) -> None:
    """After the disturbance the track is as good as before it (the joints' mean within
    ``degrees``, the pelvis within 2 px), and hardly a frame before it was marked."""
    assert result.after.joints < result.before.joints + degrees, result
    assert result.after.pelvis < 2.0 and result.before.pelvis < 2.0, result
    assert result.false_marks <= 2, result


@pytest.mark.parametrize("kind, seed", [("pillar", 0), ("panel", 1)])
def test_a_walker_hidden_by_an_occluder_is_marked_and_found_again(tracked, kind, seed):
    shots, rows, result = tracked(kind, seed)
    hidden = [row.status for shot, row in zip(shots, rows) if shot.hidden >= 0.5]
    assert hidden and set(hidden) <= NOT_SEEN, hidden  # (every one)
    found_again(result, 3, 4)  # (0–2, 0–2 frames)
    # The panel drags the silhouette's centroid along; the position is predicted from her own
    # velocity while the two are merged (17 px without; with, 1.2–18.6, 1.5 on this walk). The
    # frames merged are initialized again from the key poses and the better fit kept, which
    # lands now here, now there: on the panel walks of seeds 0–3, 15.0, 5.5, 20.3 and 13.7 px
    # with main at eb30ba8, 17.4, 15.8, 10.8 and 14.0 with the feet no longer scaled by the build
    # and the failure threshold at 0.018 (5.7 on this walk at 0.02).
    assert result.during.pelvis < 18.0, result
    settled(result)


def test_black_frames_are_no_view_and_the_walker_is_found_again(tracked):
    shots, rows, result = tracked("blank")
    black = [row for shot, row in zip(shots, rows) if shot.disturbed]
    assert len(black) == 8 and all(row.status == "no view" and row.pose is None for row in black)
    found_again(result, 2, 3)  # (0, 0–1)
    settled(result)


def test_a_walker_who_leaves_and_comes_back_is_found_facing_the_new_way(tracked):
    shots, rows, result = tracked("exit", 1)
    outside = [row for shot, row in zip(shots, rows) if shot.status == "outside"]
    assert outside and all(row.pose is None and row.status in NOT_SEEN for row in outside)
    found_again(result, 3, 4)  # (0, 0–2)
    back = [row for shot, row in zip(shots, rows) if shot.index >= result.end]
    # joint angles are measured from the facing: facing the wrong way, they are far off
    assert result.after.joints < 12.0 and all(row.pose is not None for row in back), result
    settled(result)


def test_a_passer_by_behind_the_walker_does_not_take_the_track(tracked):
    shots, rows, result = tracked("passer-by")
    during = [np.hypot(row.pose.x - shot.pose.x, row.pose.y - shot.pose.y)
              for shot, row in zip(shots, rows) if shot.disturbed and row.pose is not None]
    assert len(during) >= result.end - result.start - 1 and max(during) < 12.0, during  # (1.1–5.4 px mean)
    found_again(result, 2, 3)  # (0–1, 0–1)
    settled(result)


def test_a_sudden_change_of_the_light_is_matched(tracked):
    shots, rows, result = tracked("lighting", 1)
    assert not any(row.status in NOT_SEEN - {"uncertain"} for row in rows)
    found_again(result, 1, 2)  # (0, 0)
    settled(result, degrees=3.0)


# --- the parts, on true silhouettes --------------------------------------------------------------


def silhouettes(walker: synth.Walker, scene: synth.Scene, frames: int):
    """True silhouettes and their edge maps, with the true poses."""
    model, camera = gaitrs.BodyModel(walker.stature), scene.camera()
    for pose in synth.trajectory(walker, scene, frames):
        mask, _ = gaitrs.render(model, pose, camera, walker.direction)
        yield pose, mask


def test_the_tracker_marks_a_silhouette_it_cannot_explain_uncertain():
    walker, scene = synth.Walker(stature=150), synth.Scene(384, 288)
    tracker = gaitrs.Tracker(model=gaitrs.BodyModel(150), camera=scene.camera())
    statuses = []
    for index, (pose, mask) in enumerate(silhouettes(walker, scene, 36)):
        mask = mask.copy()
        if index in (30, 31):  # a box as large as the walker beside her, touching her
            x = int(pose.x) + 20
            mask[int(pose.y) - 60 : int(pose.y) + 60, x : x + 50] = 255
        if index in (33, 34):  # her upper half hidden
            mask[: int(pose.y) - 20] = 0
        tracker.step(mask, edge_map(mask))
        statuses.append(tracker.status)
    assert "uncertain" not in statuses[:30], statuses
    assert statuses[30:32] == ["uncertain"] * 2 and statuses[33:35] == ["uncertain"] * 2, statuses


def blob(x: float, y: float, area: int) -> Blob:
    mask = np.zeros((100, 300), np.uint8)
    mask.flat[:area] = 255
    return Blob(mask, cv2.boundingRect(mask), (x, y))


def test_the_trail_keeps_the_walker_through_a_merge():
    trail = Trail()
    for step in range(5):
        trail.add(blob(10 + 3 * step, 50, 1000))
    assert trail.size() == 1000 and trail.expected() == pytest.approx((25, 50))
    trail.add(blob(60, 50, 4000))  # merged with something larger: not followed
    trail.add(blob(70, 50, 4000))
    assert trail.expected() == pytest.approx((31, 50))
    trail.add(None)
    assert trail.expected() == pytest.approx((34, 50))
    trail.add(blob(34, 50, 1000))
    assert trail.expected() == pytest.approx((37, 50))


def test_a_larger_thing_entering_does_not_take_the_walker_s_place():
    mask = np.zeros((100, 300), np.uint8)
    mask[20:90, 40:60] = 255  # the walker, 1400 px
    mask[0:100, 250:300] = 255  # a panel, 5000 px, far off
    assert select_walker(mask, (50, 55), size=1400).centroid[0] == pytest.approx(49.5)
    assert select_walker(mask, (50, 55)).centroid[0] > 250  # under a third of the largest


def test_a_walker_broken_at_the_waist_keeps_her_legs_but_not_a_thing_beside_her():
    """Clothes close in colour to the wall break a walker at the threshold (the foreign walks'
    low-contrast ones): her legs, a piece as tall as her torso below it, stay hers
    (blobs.PIECE_REACH: a whole height; at 0.25 they were dropped and the stature read half)."""
    mask = np.zeros((160, 300), np.uint8)
    mask[10:70, 40:70] = 255  # head and torso, 1800 px
    mask[78:150, 44:66] = 255  # legs below, 8 px apart, 1584 px: centroid 44 px below the torso
    mask[20:60, 200:230] = 255  # a thing beside her, 1200 px
    blob = select_walker(mask, (55, 40))
    assert blob.box == (40, 10, 30, 140)
    assert not blob.mask[:, 200:].any()
