"""The six shipped key poses cover real walking cycles, in phase order, symmetrically.

Runs against the installed package. The reproducibility tests also need the clustering tool
(``<repo>/tools/cluster_key_poses.py``) and are skipped, saying so, without it.

Measured on the shipped data (distances are RMS over the ten angles, degrees):
the farthest pose of any cycle from its nearest key pose is 11.4 (children, very fast; adults at
most 10.3); per cycle the mean distance is at most 6.5; each key pose is within 3.3 of the mean
of the cycles at its own phase; a cycle's nearest key pose is the one whose phase range holds
the phase for 80–98 % of the cycle (mean over cycles 92 %); mirrored key poses match their
partners to 0.01.
"""

import importlib.util
import json
import sys
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from gaitrs import gait_cycles, key_poses

COVERAGE_DEG = 12.0
MEAN_COVERAGE_DEG = 7.0
OWN_PHASE_DEG = 5.0
MIRROR_DEG = 2.0
MIN_PHASE_AGREEMENT, MEAN_PHASE_AGREEMENT = 0.75, 0.9
PHASE = np.arange(1000) / 1000.0
POSES = key_poses.load()
KEYS = key_poses.as_array()
NAMES = list(gait_cycles.JOINT_NAMES)
MIRROR = [NAMES.index(n[:-1] + {"l": "r", "r": "l"}[n[-1]]) for n in NAMES]
TOOL = Path(__file__).resolve().parents[1] / "tools" / "cluster_key_poses.py"


def rms_distance(poses: np.ndarray, keys: np.ndarray = KEYS) -> np.ndarray:
    """(n, k) RMS distances (deg) over the ten angles between poses and key poses."""
    return np.sqrt(np.mean((poses[:, None, :] - keys[None, :, :]) ** 2, axis=2))


def covering(phase: np.ndarray) -> np.ndarray:
    """Index of the key pose whose phase range holds each phase."""
    return np.array([pose.covers(phase) for pose in POSES]).argmax(axis=0)


def cycles() -> dict[str, np.ndarray]:
    """Every shipped gait cycle's poses at PHASE."""
    return {name: gait_cycles.load(name).angles(PHASE) for name in gait_cycles.available()}


def test_six_key_poses_named_and_ordered_by_phase():
    assert len(POSES) == 6
    assert [p.name for p in POSES] == [f"key{i}" for i in range(6)]
    phases = [p.phase for p in POSES]
    assert phases == sorted(phases) and all(0.0 <= p < 1.0 for p in phases)
    assert KEYS.shape == (6, 10)
    assert key_poses.JOINT_NAMES == gait_cycles.JOINT_NAMES
    for pose, row in zip(POSES, KEYS):
        assert list(pose.angles) == NAMES and list(pose.spread) == NAMES
        np.testing.assert_array_equal(pose.as_array(), row)
        assert all(0.0 < s < 15.0 for s in pose.spread.values())
        assert pose.size > 0


def test_phase_ranges_are_contiguous_and_tile_the_cycle():
    starts = [p.phase_range[0] for p in POSES]
    ends = [p.phase_range[1] for p in POSES]
    for i, (start, end) in enumerate(zip(starts, ends)):
        assert 0.0 <= start < 1.0 and start < end <= start + 1.0
        assert end == pytest.approx(starts[(i + 1) % 6] + (i == 5), abs=1e-9)
        assert POSES[i].covers(POSES[i].phase), "a key pose's mean phase lies in its own range"
    assert sum(e - s for s, e in zip(starts, ends)) == pytest.approx(1.0)
    inside = np.array([p.covers(PHASE) for p in POSES])
    assert np.all(inside.sum(axis=0) == 1), "every phase lies in exactly one range"


def test_every_phase_of_every_real_cycle_is_near_a_key_pose():
    for name, poses in cycles().items():
        nearest = rms_distance(poses).min(axis=1)
        assert nearest.max() <= COVERAGE_DEG, (name, nearest.max())
        assert nearest.mean() <= MEAN_COVERAGE_DEG, (name, nearest.mean())


def test_each_key_pose_is_the_real_cycles_at_its_phase():
    """Fails if the angles and phases disagree, e.g. left and right swapped."""
    mean_cycle = np.mean(list(cycles().values()), axis=0)
    own = np.rint(np.array([p.phase for p in POSES]) * len(PHASE)).astype(int) % len(PHASE)
    distance = rms_distance(mean_cycle[own]).diagonal()
    assert distance.max() <= OWN_PHASE_DEG, distance
    agreement = {name: np.mean(rms_distance(poses).argmin(axis=1) == covering(PHASE))
                 for name, poses in cycles().items()}
    assert min(agreement.values()) >= MIN_PHASE_AGREEMENT, agreement
    assert np.mean(list(agreement.values())) >= MEAN_PHASE_AGREEMENT, agreement


def test_sides_follow_the_contract():
    """Right initial contact (phase 0): right thigh forward; left at 0.5; right swing ~0.72."""
    def at(phase: float) -> dict[str, float]:
        return POSES[int(covering(np.array([phase]))[0])].angles

    assert at(0.0)["hip_r"] > at(0.0)["hip_l"] + 20
    assert at(0.5)["hip_l"] > at(0.5)["hip_r"] + 20
    assert at(0.72)["knee_r"] > at(0.72)["knee_l"] + 25
    assert at(0.22)["knee_l"] > at(0.22)["knee_r"] + 25
    # Arms swing against the legs: with the right thigh forward, the right arm is back.
    assert at(0.0)["shoulder_r"] < at(0.0)["shoulder_l"]


def test_key_poses_are_closed_under_mirroring():
    mirrored = KEYS[:, MIRROR]
    distance = rms_distance(mirrored)
    for i, pose in enumerate(POSES):
        j = int(distance[i].argmin())
        assert distance[i, j] <= MIRROR_DEG, (pose.name, distance[i])
        assert POSES[j].name == pose.mirror
        assert POSES[j].covers(pose.phase + 0.5), "the mirror is half a cycle on"
        assert j == (i + 3) % 6


def test_header_names_the_sources_and_method():
    head = key_poses.header()
    assert [s["name"] for s in head["sources"]] == gait_cycles.available()
    assert all(f["path"] and f["terms"] for s in head["sources"] for f in s["files"])
    assert head["method"]["k"] == 6 and isinstance(head["method"]["seed"], int)
    assert head["command"] == "python3 tools/cluster_key_poses.py"
    assert max(head["coverage_rms_deg"].values()) <= COVERAGE_DEG
    assert sum(p.size for p in POSES) == 2 * 100 * len(head["sources"])


def test_load_returns_fresh_objects():
    first = key_poses.load()
    first[0].angles["hip_l"] = 1e6
    assert key_poses.load()[0].angles["hip_l"] != 1e6


@pytest.fixture(scope="module")
def tool():
    """The clustering tool, loaded from the repository."""
    if not TOOL.exists():
        pytest.skip(f"clustering tool not found at {TOOL}")
    spec = importlib.util.spec_from_file_location("cluster_key_poses", TOOL)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up here
    spec.loader.exec_module(module)
    return module


def shipped(name: str) -> str:
    """A shipped data file's text."""
    return resources.files("gaitrs.data").joinpath(name).read_text("utf-8")


def test_clustering_is_reproducible_and_matches_the_shipped_json(tool):
    doc = json.loads(shipped("gait_cycles.json"))
    first, second = tool.render(tool.compute(doc)), tool.render(tool.compute(doc))
    assert first == second
    assert first == shipped("key_poses.json"), (
        "key_poses.json is stale: regenerate with python3 tools/cluster_key_poses.py")


def test_kmeans_is_deterministic_and_restarts_agree(tool):
    data = tool.training_set(json.loads(shipped("gait_cycles.json")))
    a = tool.kmeans(data.poses, data.weights)
    b = tool.kmeans(data.poses, data.weights)
    np.testing.assert_array_equal(a.centres, b.centres)
    np.testing.assert_array_equal(a.labels, b.labels)
    other = tool.kmeans(data.poses, data.weights, seed=7)
    assert other.inertia == pytest.approx(a.inertia, rel=1e-6), "another seed, same optimum"
