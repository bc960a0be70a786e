"""Long runs, the fast part: a walker who keeps walking (gaitrs.synth.pacing) streamed through
the Tracker gives the same output in two processes (another hash seed, one thread), its state
does not grow, and its pelvis does not drift. The 20,000-frame runs (memory, drift, gaitrs track
and gaitrs batch with 1 and 2 workers) are benchmarks/long_run.py, which .ci/soak runs."""

import itertools
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest

import gaitrs
from gaitrs import synth

WALKER, SCENE = synth.Walker(stature=120.0), synth.Scene(288, 200, seed=3)
FRAMES = 240  # four crossings


def silhouettes(frames: int):
    model, camera = gaitrs.BodyModel(WALKER.stature), SCENE.camera()
    for pose, direction in itertools.islice(synth.pacing(WALKER, SCENE), frames):
        mask, _ = gaitrs.render(model, pose, camera, direction)
        yield pose, (mask, gaitrs.edge_map(mask))


_DIGEST = """
import hashlib, itertools, json, sys
sys.path.insert(0, sys.argv[1])
from test_long_runs import FRAMES, SCENE, silhouettes
import gaitrs
digest = hashlib.sha256()
for result in gaitrs.Tracker(camera=SCENE.camera()).track(frame for _, frame in silhouettes(FRAMES)):
    fields = result.pose.to_dict() if result.pose is not None else {}
    digest.update(json.dumps([result.index, fields, result.status, result.score]).encode())
print(digest.hexdigest())
"""


def test_the_tracker_gives_the_same_output_in_another_process_whatever_the_hash_seed_and_threads():
    here = os.path.dirname(__file__)
    digests = set()
    for env in ({"PYTHONHASHSEED": "0"}, {"PYTHONHASHSEED": "4321", "OMP_NUM_THREADS": "1", "OPENCV_FOR_THREADS_NUM": "1"}):
        result = subprocess.run([sys.executable, "-c", _DIGEST, here], capture_output=True, text=True, timeout=120,
                                env=os.environ | env)
        assert result.returncode == 0, result.stderr
        digests.add(result.stdout.strip())
    assert len(digests) == 1


def test_a_walker_who_keeps_walking_stays_in_view_and_turns_at_each_side():
    steps = list(itertools.islice(synth.pacing(WALKER, SCENE), 300))
    xs, directions = np.array([pose.x for pose, _ in steps]), [direction for _, direction in steps]
    assert xs.min() == pytest.approx(WALKER.margin()) and xs.max() <= SCENE.width - 1 - WALKER.margin() + 1e-9
    turns = [i for i in range(1, len(steps)) if directions[i] != directions[i - 1]]
    assert len(turns) >= 4 and all(np.sign(xs[i + 1] - xs[i]) == directions[i] for i in range(len(xs) - 1) if i + 1 not in turns)
    shots = list(synth.render_pacing(WALKER, SCENE, 60))
    assert all(shot.status == "visible" for shot in shots) and shots[30].pose == steps[30][0]


def test_the_tracker_s_state_stays_bounded_and_its_pelvis_does_not_drift():
    tracker = gaitrs.Tracker(model=gaitrs.BodyModel(WALKER.stature), camera=SCENE.camera())
    sizes, errors = [], []
    for pose, (mask, edges) in silhouettes(2 * FRAMES):
        found = tracker.step(mask, edges)
        errors.append(np.hypot(found.x - pose.x, found.y - pose.y))
        sizes.append(len(pickle.dumps(tracker)))
    # the state is the last frames (since the last turn, two gait cycles at most) and the facing
    assert max(sizes[FRAMES:]) <= 1.02 * max(sizes[:FRAMES]), (max(sizes[:FRAMES]), max(sizes[FRAMES:]))
    first, last = np.mean(errors[: FRAMES // 2]), np.mean(errors[-FRAMES // 2 :])
    assert first < 1.5 and last < max(first + 0.5, 1.5 * first), (first, last)
