"""Real walks shipped for the foreign-body walker look like walking, with the contract's signs.

Runs against the installed package (no data folder needed: the trials are shipped in
``gaitrs/data/walks.json``). Signs are checked by correlating every leg joint's mean stride with
the CGM2.3 normative curve of the same joint: a flipped sign would give a strongly negative
correlation.
"""

import numpy as np
import pytest

from gaitrs import gait_cycles
from gaitrs.foreign import motion

TRIALS = motion.available()
J = motion.JOINT_NAMES
CGM23 = gait_cycles.load("cgm23")
STRIDE_SAMPLES = 100
LOCAL_LAG = 5          # samples of STRIDE_SAMPLES: ±5 % of the cycle

# Normal adult walking, lab-frame segment angles (deg), with room for these subjects' own styles
# (CMU 35 keeps its knees >= 13 deg; CMU 07 swings its hips -31..39 and its arms -35..18).
BOUNDS = {"hip": (-40.0, 45.0), "knee": (-10.0, 85.0), "ankle": (-35.0, 40.0),
          "shoulder": (-45.0, 35.0), "elbow": (0.0, 80.0)}
TRUNK_BOUNDS = (-15.0, 15.0)
# Measured (walks.json of this derivation): hip >= 0.99, knee >= 0.81 (cmu_07_07 right, whose
# stance flexion reaches 40 deg; the others >= 0.85), ankle >= 0.88 except cmu_07_07 right (0.71:
# that subject's CMU foot fit) and opensim_subject01 left (0.75: its IK ankle). The ankle's bound
# is therefore lower: still far from the strongly negative value a flipped sign would give.
MIN_CORRELATION = {"hip": 0.8, "knee": 0.8, "ankle": 0.6}


def minima(x: np.ndarray, fps: float) -> list[int]:
    """Frames of local minima below the median that are the deepest within ±0.3 s."""
    h = int(round(0.3 * fps))
    return [i for i in range(1, len(x) - 1)
            if x[i] == x[max(0, i - h):i + h + 1].min() and x[i] < x[i - 1]
            and x[i] <= x[i + 1] and x[i] < np.median(x)]


def strides(walk: motion.Motion, side: str) -> np.ndarray:
    """(k, 100, 10) strides of one side, cut at that hip's extension peaks (its minima)."""
    cuts = minima(walk.angles[:, J.index(f"hip_{side}")], walk.fps)
    frames = np.arange(len(walk.trunk))
    out = []
    for a, b in zip(cuts[:-1], cuts[1:]):
        x = np.linspace(a, b, STRIDE_SAMPLES, endpoint=False)
        out.append(np.column_stack([np.interp(x, frames, c) for c in walk.angles.T]))
    return np.array(out)


def correlations(walk: motion.Motion, side: str) -> dict[str, float]:
    """Leg joint → correlation of the mean stride with CGM23, aligned at the lag best for the
    three together, then per joint by at most ±5 % of the cycle (subjects differ in timing)."""
    mean = strides(walk, side).mean(axis=0)
    ref = CGM23.angles(np.arange(STRIDE_SAMPLES) / STRIDE_SAMPLES)
    cols = {j: J.index(f"{j}_{side}") for j in ("hip", "knee", "ankle")}

    def corr(c: int, lag: int) -> float:
        return float(np.corrcoef(mean[:, c], np.roll(ref[:, c], lag))[0, 1])

    lag = max(range(STRIDE_SAMPLES), key=lambda k: sum(corr(c, k) for c in cols.values()))
    return {j: max(corr(c, lag + k) for k in range(-LOCAL_LAG, LOCAL_LAG + 1))
            for j, c in cols.items()}


def stride_frames(walk: motion.Motion) -> int:
    """Stride length in frames: the right knee's autocorrelation peak between 0.7 and 2 s."""
    x = walk.angles[:, J.index("knee_r")] - walk.angles[:, J.index("knee_r")].mean()
    ac = np.correlate(x, x, "full")[len(x) - 1:] / np.arange(len(x), 0, -1)
    lo, hi = int(0.7 * walk.fps), min(int(2.0 * walk.fps), len(x) - 2)
    return lo + int(np.argmax(ac[lo:hi]))


def test_real_trials_are_shipped():
    assert {"cmu_35_01", "cmu_07_07", "opensim_rajagopal", "gaitanalysistoolkit"} <= set(TRIALS)


@pytest.mark.parametrize("name", TRIALS)
def test_trial_is_finite_and_within_walking_ranges(name):
    walk = motion.load(name)
    assert walk.angles.shape == (len(walk.trunk), 10) and walk.fps > 0
    assert 1.5 <= walk.seconds() <= 10.0
    assert np.isfinite(walk.angles).all() and np.isfinite(walk.trunk).all()
    for c, joint in enumerate(J):
        lo, hi = BOUNDS[joint.split("_")[0]]
        assert lo <= walk.angles[:, c].min() and walk.angles[:, c].max() <= hi, joint
    assert TRUNK_BOUNDS[0] <= walk.trunk.min() and walk.trunk.max() <= TRUNK_BOUNDS[1]
    assert "Files:" in walk.source and walk.derivation


@pytest.mark.parametrize("name", TRIALS)
def test_hips_alternate_half_a_stride_apart(name):
    walk = motion.load(name)
    half = int(round(stride_frames(walk) / 2))
    left, right = walk.angles[:, J.index("hip_l")], walk.angles[:, J.index("hip_r")]
    assert np.corrcoef(left, right)[0, 1] < -0.5                         # opposite at once
    assert np.corrcoef(left[half:], right[:-half])[0, 1] > 0.8            # alike half a stride on


@pytest.mark.parametrize("name", TRIALS)
@pytest.mark.parametrize("side", "lr")
def test_knee_swing_peak_is_normal(name, side):
    knee = motion.load(name).angles[:, J.index(f"knee_{side}")]
    assert 45.0 <= knee.max() <= 80.0


@pytest.mark.parametrize("name", TRIALS)
@pytest.mark.parametrize("side", "lr")
def test_leg_joints_follow_the_normative_curves(name, side):
    for joint, r in correlations(motion.load(name), side).items():
        assert r > MIN_CORRELATION[joint], f"{joint}_{side}: r = {r:.2f}"


@pytest.mark.parametrize("name", TRIALS)
def test_shoulder_swings_against_the_same_side_hip(name):
    walk = motion.load(name)
    for s in "lr":
        r = np.corrcoef(walk.angles[:, J.index(f"hip_{s}")],
                        walk.angles[:, J.index(f"shoulder_{s}")])[0, 1]
        assert r < -0.3, f"{s}: r = {r:.2f}"


@pytest.mark.parametrize("name", TRIALS)
@pytest.mark.parametrize("fps", [25.0, 30.0, 240.0])
def test_resampled_keeps_the_walk(name, fps):
    walk = motion.load(name)
    new = walk.resampled(fps)
    assert new.fps == fps and new.name == walk.name
    assert abs(new.seconds() - walk.seconds()) <= 1.0 / min(fps, walk.fps) + 1e-9
    np.testing.assert_allclose(new.angles.mean(axis=0), walk.angles.mean(axis=0), atol=0.6)
    np.testing.assert_allclose(np.ptp(new.angles, axis=0), np.ptp(walk.angles, axis=0), atol=2.5)
    assert np.abs(np.diff(new.angles, axis=0)).max() <= 1.2 * np.abs(
        np.diff(walk.angles, axis=0)).max() * walk.fps / fps + 0.5


def test_resampled_at_a_multiple_passes_through_the_frames():
    walk = motion.load("cmu_35_01")
    np.testing.assert_allclose(walk.resampled(240.0).angles[::2], walk.angles, atol=1e-9)


def test_resampled_refuses_a_bad_rate():
    with pytest.raises(ValueError):
        motion.load("cmu_35_01").resampled(0.0)


def test_unknown_name_is_refused_with_the_available_ones():
    with pytest.raises(ValueError, match="cmu_35_01"):
        motion.load("moonwalk")


def varied(seed: int = 0, seconds: float = 12.0, fps: float = 50.0) -> motion.Motion:
    return motion.varied_cycle("cgm23", seconds, fps, np.random.default_rng(seed))


def test_varied_cycle_has_the_asked_length_and_is_seeded():
    walk = varied()
    assert walk.angles.shape == (600, 10) and walk.fps == 50.0
    np.testing.assert_array_equal(walk.angles, varied().angles)
    assert not np.allclose(walk.angles, varied(seed=1).angles)


def test_varied_cycle_strides_differ_by_a_few_degrees():
    s = strides(varied(seconds=20.0), "r")
    rms = np.sqrt(np.mean((s[1:] - s[:-1]) ** 2, axis=(1, 2)))
    assert len(rms) >= 10
    assert 0.5 <= rms.min() and rms.max() <= 5.0


def test_varied_cycle_stride_times_vary_like_real_walkers():
    walk = varied(seconds=60.0)
    times = np.diff(minima(walk.angles[:, J.index("hip_r")], walk.fps)) / walk.fps
    cv = times.std() / times.mean()
    assert 0.01 <= cv <= 0.05


def test_varied_cycle_is_continuous():
    walk = varied(fps=100.0)
    jumps = np.abs(np.diff(walk.angles, axis=0)).max(axis=0)
    mean_cycle = CGM23.angles(np.arange(1000) / 1000.0)
    steepest = np.abs(np.diff(mean_cycle, axis=0)).max(axis=0) * 1000.0 / (1.1 * walk.fps)
    assert (jumps <= 1.4 * steepest + 0.2).all()
    assert np.abs(np.diff(walk.trunk)).max() < 0.5


def test_varied_cycle_refuses_unknown_cycles():
    with pytest.raises(ValueError, match="unknown gait cycle"):
        motion.varied_cycle("moonwalk", 2.0, 25.0, np.random.default_rng(0))
