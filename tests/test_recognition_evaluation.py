"""Identification (CMC), verification (ROC, EER), distances and fusion on constructed cases."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gaitrs import InvalidInputError
from gaitrs.recognition import cmc, equal_error_rate, evaluate, recognize_arrays, roc
from gaitrs.recognition.cohort import cohort_normalize
from gaitrs.recognition.distances import euclidean, pairwise, shift_tolerant, static_distances
from gaitrs.recognition.evaluation import genuine_impostor, probe_ranks
from gaitrs.recognition.fusion import fuse, pair_reliability, reliability, z_normalize


def symmetric(upper):
    matrix = np.array(upper, float)
    return np.triu(matrix, 1) + np.triu(matrix, 1).T


# a1 a2 b1 b2 c1: a1's nearest is b1 (2nd subject: a at 3 vs b at 1, c at 5) -> rank 2
DISTANCES = symmetric([
    [0, 3, 1, 4, 5],
    [0, 0, 6, 2, 7],
    [0, 0, 0, 8, 9],
    [0, 0, 0, 0, 9],
    [0, 0, 0, 0, 0],
])
LABELS = ["a", "a", "b", "b", "c"]


def test_ranks_and_cmc_have_the_known_answer():
    # a1: a 3, b 1, c 5 -> 2; a2: a 3, b 2, c 7 -> 2; b1: b 8, a 1, c 9 -> 2; b2: b 8, a 2, c 9 -> 2;
    # c1 has no other sequence and is not a probe
    assert probe_ranks(DISTANCES, LABELS).tolist() == [2, 2, 2, 2]
    assert cmc(DISTANCES, LABELS).tolist() == [0.0, 1.0, 1.0]
    better = DISTANCES.copy()
    better[0, 1] = better[1, 0] = 0.5
    assert probe_ranks(better, LABELS).tolist() == [1, 1, 2, 2]
    assert evaluate(better, LABELS).rank1 == 0.5


def test_a_tie_counts_against_the_probe():
    tied = symmetric([[0, 1, 1], [0, 0, 2], [0, 0, 0]])
    assert probe_ranks(tied, ["a", "a", "b"]).tolist() == [2, 1]


def test_genuine_and_impostor_pairs_are_split_by_label():
    genuine, impostor = genuine_impostor(DISTANCES, LABELS)
    assert sorted(genuine) == [3, 8]
    assert sorted(impostor) == [1, 2, 4, 5, 6, 7, 9, 9]


def test_eer_known_answers():
    assert equal_error_rate([1, 2, 3], [4, 5, 6]) == 0.0
    assert equal_error_rate([4, 5, 6], [1, 2, 3]) == 1.0
    # genuine 1 2 3 4, impostor 3.5 5 6 7: at t = 3 FAR 0, FRR 1/4; at t = 3.5 FAR 1/4, FRR 1/4
    assert equal_error_rate([1, 2, 3, 4], [3.5, 5, 6, 7]) == pytest.approx(0.25)
    # interleaved: at t = 2 FAR 1/2 FRR 1/2
    assert equal_error_rate([1, 3], [2, 4]) == pytest.approx(0.5)


def test_the_roc_runs_from_all_rejected_to_all_accepted():
    curve = roc([1, 2, 3], [2.5, 4])
    assert curve.far[0] == 0 and curve.frr[0] == 1 and curve.far[-1] == 1 and curve.frr[-1] == 0
    assert np.all(np.diff(curve.far) >= 0) and np.all(np.diff(curve.frr) <= 0)


@settings(max_examples=100, deadline=None)
@given(genuine=st.lists(st.integers(0, 20), min_size=1, max_size=30),
       impostor=st.lists(st.integers(0, 20), min_size=1, max_size=30))
def test_the_eer_lies_between_the_rocs_bounds(genuine, impostor):
    curve = roc(genuine, impostor)
    eer = equal_error_rate(genuine, impostor)
    assert np.max(np.minimum(curve.far, curve.frr)) - 1e-12 <= eer <= np.min(np.maximum(curve.far, curve.frr)) + 1e-12


def test_the_shift_tolerant_distance_forgives_a_small_shift_only():
    phase = np.arange(64) / 64
    cycle = np.stack([30 * np.sin(2 * np.pi * phase), 50 * np.sin(2 * np.pi * phase) ** 2], axis=1)
    shifted = np.roll(cycle, 2, axis=0)
    assert euclidean(cycle, shifted) > 3
    assert shift_tolerant(cycle, shifted, max_shift=3) == pytest.approx(0.0)
    assert shift_tolerant(cycle, np.roll(cycle, 6, axis=0), max_shift=3) > 3
    assert euclidean(cycle, cycle + 2.0) == pytest.approx(2.0)


def test_static_distances_weigh_each_feature_by_its_spread():
    static = np.array([[170.0, 1.0], [180.0, 1.0], [170.0, 1.2]])
    matrix = static_distances(static)
    assert matrix[0, 1] == pytest.approx(matrix[0, 2])
    assert np.allclose(np.diag(matrix), 0) and np.allclose(matrix, matrix.T)


def test_fusion_z_normalizes_each_matrix():
    a = symmetric([[0, 1, 2], [0, 0, 3], [0, 0, 0]])
    normalized = z_normalize(a)
    pairs = normalized[~np.eye(3, dtype=bool)]
    assert pairs.mean() == pytest.approx(0) and pairs.std() == pytest.approx(1)
    assert fuse([a, 100 * a]) == pytest.approx(normalized)
    assert fuse([a, 100 * a[::-1, ::-1]], weights=(1, 0)) == pytest.approx(normalized)


def test_fusion_beats_either_feature_where_each_has_its_confusion():
    # four subjects × two sequences; the dynamic feature confuses a with b, the static c with d
    labels = ["a", "a", "b", "b", "c", "c", "d", "d"]
    dynamic_codes = np.array([0, 0.2, 0.1, 0.3, 5, 5.2, 10, 10.2])
    static_codes = np.array([[0.0], [0.2], [5], [5.2], [10], [10.3], [10.1], [10.4]])
    dynamic = np.repeat(dynamic_codes[:, None, None], 4, axis=1)
    scores = recognize_arrays(dynamic, labels, static_codes)
    assert scores["dynamic"].rank1 < 1 and scores["static"].rank1 < 1
    assert scores["fused"].rank1 == 1.0 and scores["fused"].eer < min(scores["dynamic"].eer, scores["static"].eer)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 7), scale=st.floats(0.01, 100.0))
def test_the_all_at_once_euclidean_matrix_matches_pair_by_pair(seed, n, scale):
    features = 30 + scale * np.random.default_rng(seed).normal(size=(n, 8, 2))
    matrix = pairwise(features)
    reference = pairwise(features, lambda a, b: euclidean(a, b))
    assert np.allclose(matrix, matrix.T) and np.all(np.diag(matrix) == 0)
    assert matrix == pytest.approx(reference, rel=1e-6, abs=1e-6 * scale)


@pytest.mark.parametrize("call", [
    lambda: cmc(np.zeros((3, 3)), ["a", "b", "c"]),
    lambda: cmc(np.zeros((2, 3)), ["a", "b"]),
    lambda: evaluate(np.full((2, 2), np.nan), ["a", "a"]),
    lambda: equal_error_rate([], [1.0]),
    lambda: recognize_arrays(np.zeros((3, 4)), ["a", "a", "b"]),
    lambda: recognize_arrays(np.zeros((3, 4, 2)), ["a", "a", "b"], distance="manhattan"),
    lambda: recognize_arrays(np.zeros((3, 4, 2)), ["a", "a", "b"], static=np.zeros((2, 2))),
    lambda: fuse([np.zeros((2, 2))], weights=(0,)),
])
def test_bad_input_is_refused(call):
    with pytest.raises(InvalidInputError):
        call()


def cohort_reference(distances):
    """Cohort normalization pair by pair, straight from its definition."""
    n = len(distances)
    out = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            if i == j:
                continue
            z = []
            for a, b in ((i, j), (j, i)):
                cohort = np.array([distances[a][k] for k in range(n) if k not in (a, b)])
                spread = cohort.std()
                z.append((distances[a][b] - cohort.mean()) / (spread if spread > 1e-9 else 1.0))
            out[i, j] = sum(z) / 2
    return out


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(3, 9), scale=st.floats(0.01, 100.0))
def test_cohort_normalization_matches_its_definition(seed, n, scale):
    points = scale * np.random.default_rng(seed).normal(size=(n, 3))
    distances = np.sqrt(((points[:, None] - points[None]) ** 2).sum(axis=2))
    assert cohort_normalize(distances) == pytest.approx(cohort_reference(distances), rel=1e-6, abs=1e-6)


def test_cohort_normalization_takes_an_even_cohort_as_spread_1():
    distances = symmetric([[0, 2, 5], [0, 0, 5], [0, 0, 0]])
    # pair (0, 1): each side's cohort is sequence 2 alone, at 5: z = (2 − 5) / 1 on both sides
    assert cohort_normalize(distances)[0, 1] == pytest.approx(-3.0)


def test_cohort_normalization_rescues_the_genuine_pair_of_a_badly_tracked_sequence():
    # four subjects × two sequences, genuine pairs at 1 and impostors at 3, but a1 was tracked
    # badly and lies 4 times as far from everything. Plainly a1–a2 (4) lies beyond 18 impostor
    # pairs (3): the ROC goes from (FAR 0, FRR 1/4) at 1 to (3/4, 1/4) at 3, EER 1/4. Against
    # each side's cohort it is the nearest pair of all (−3.5; other genuine pairs −1.04,
    # impostors −0.45 and above): EER 0. So is identification: plainly, probe a2 finds the three
    # other subjects at 3 before a1 at 4 (rank 4, rank-1 7/8); normalized, every probe is right.
    labels = ["a", "a", "b", "b", "c", "c", "d", "d"]
    distances = np.where(np.equal.outer(labels, labels), 1.0, 3.0)
    distances[0] *= 4
    distances[:, 0] *= 4
    np.fill_diagonal(distances, 0)
    assert evaluate(distances, labels).eer == pytest.approx(0.25)
    normalized = cohort_normalize(distances)
    assert normalized[0, 1] == pytest.approx(-3.5)
    assert normalized[2, 3] == pytest.approx((1 - 4.5) / np.sqrt(11.25))
    assert evaluate(normalized, labels).eer == 0.0 and evaluate(normalized, labels).rank1 == 1.0
    assert evaluate(distances, labels).cmc.tolist() == [7 / 8, 7 / 8, 7 / 8, 1.0]


def test_recognize_arrays_normalizes_by_cohort_unless_told_not_to():
    rng = np.random.default_rng(5)
    labels = [s for s in "abcde" for _ in range(3)]
    dynamic = rng.normal(size=(15, 8, 2)) + np.repeat(rng.normal(scale=2, size=(5, 8, 2)), 3, axis=0)
    static = rng.normal(size=(15, 2))
    both = {n: recognize_arrays(dynamic, labels, static, normalize=n) for n in ("cohort", "none")}
    dynamic_distances = pairwise(dynamic)
    assert both["none"]["dynamic"].eer == evaluate(dynamic_distances, labels).eer
    assert both["cohort"]["dynamic"].eer == evaluate(cohort_normalize(dynamic_distances), labels).eer
    fused = fuse([cohort_normalize(dynamic_distances), cohort_normalize(static_distances(static))])
    assert both["cohort"]["fused"].eer == evaluate(fused, labels).eer
    with pytest.raises(InvalidInputError, match="normalization"):
        recognize_arrays(dynamic, labels, normalize="t-norm")
    with pytest.raises(InvalidInputError, match="n ≥ 3"):
        cohort_normalize(np.zeros((2, 2)))


def ranks_reference(distances, labels):
    """Probe ranks one probe and one subject at a time, ties against the probe."""
    ranks = []
    for probe, own_label in enumerate(labels):
        nearest = {}
        for other, label in enumerate(labels):
            if other != probe:
                nearest[label] = min(nearest.get(label, np.inf), distances[probe][other])
        if own_label in nearest:
            ranks.append(1 + sum(d <= nearest[own_label] for s, d in nearest.items() if s != own_label))
    return ranks


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(2, 12), subjects=st.integers(1, 5), levels=st.integers(2, 6))
def test_probe_ranks_match_the_one_at_a_time_reference(seed, n, subjects, levels):
    rng = np.random.default_rng(seed)
    labels = [int(k) for k in rng.integers(0, subjects, n)]
    distances = rng.integers(1, levels, (n, n)).astype(float)  # few levels: many ties
    distances = np.triu(distances, 1) + np.triu(distances, 1).T
    assert probe_ranks(distances, labels).tolist() == ranks_reference(distances, labels)


def test_reliability_rates_a_sequence_by_its_nearest_neighbour():
    # nearest distances 1, 1, 2, 4, 1: median 1, so the fourth sequence weighs 1/4, the third 1/2
    distances = symmetric([
        [0, 1, 3, 5, 6],
        [0, 0, 3, 5, 1],
        [0, 0, 0, 4, 2],
        [0, 0, 0, 0, 4],
        [0, 0, 0, 0, 0],
    ])
    assert reliability(distances).tolist() == [1.0, 1.0, 0.5, 0.25, 1.0]
    pairs = pair_reliability(distances)
    assert pairs[2, 3] == 0.25 and pairs[0, 2] == 0.5 and pairs[0, 1] == 1.0 and np.allclose(pairs, pairs.T)
    assert reliability(np.zeros((3, 3))).tolist() == [1.0, 1.0, 1.0]  # all tied: all reliable


def test_a_lost_sequence_is_judged_by_its_static_features():
    # two subjects × three sequences; the dynamic distances are right but for a1, which lies 30
    # from everything (lost). Summed, a1's genuine pairs lie beyond the other impostor pairs
    # (z-scores (1.43 − 1.22) / 2 against (−0.69 + 0.82) / 2); weighted by reliability (1/30 for
    # a1's pairs) they fall back on the static features, which tell the subjects apart
    labels = ["a", "a", "a", "b", "b", "b"]
    same = np.equal.outer(labels, labels)
    dynamic = np.where(same, 1.0, 2.0)
    dynamic[0, 1:] = dynamic[1:, 0] = 30.0
    np.fill_diagonal(dynamic, 0)
    static = np.where(same, 0.5, 3.0)
    np.fill_diagonal(static, 0)
    assert reliability(dynamic).tolist() == pytest.approx([1 / 30, 1, 1, 1, 1, 1])
    plain, weighted = fuse([dynamic, static]), fuse([dynamic, static], [pair_reliability(dynamic), 1.0])
    assert evaluate(plain, labels).eer > 0 and evaluate(weighted, labels).eer == 0.0
    expected = (z_normalize(dynamic)[0, 1] / 30 + z_normalize(static)[0, 1]) / (1 / 30 + 1)
    assert weighted[0, 1] == pytest.approx(expected)
    with pytest.raises(InvalidInputError, match="not all 0"):
        fuse([dynamic, static], [np.zeros((6, 6)), 0.0])


def test_recognize_arrays_fuses_by_reliability_unless_told_not_to():
    rng = np.random.default_rng(8)
    labels = [s for s in "abcde" for _ in range(3)]
    dynamic = rng.normal(size=(15, 8, 2)) + np.repeat(rng.normal(scale=2, size=(5, 8, 2)), 3, axis=0)
    dynamic[4] += 6.0  # one sequence lost
    static = rng.normal(size=(15, 2)) + np.repeat(rng.normal(scale=3, size=(5, 2)), 3, axis=0)
    plain_d, plain_s = pairwise(dynamic), static_distances(static)
    d, s = cohort_normalize(plain_d), cohort_normalize(plain_s)
    scores = recognize_arrays(dynamic, labels, static)
    assert scores["fused"].eer == evaluate(fuse([d, s], [pair_reliability(plain_d), 1.0]), labels).eer
    summed = recognize_arrays(dynamic, labels, static, fusion="sum")
    assert summed["fused"].eer == evaluate(fuse([d, s]), labels).eer
    with pytest.raises(InvalidInputError, match="fusion"):
        recognize_arrays(dynamic, labels, static, fusion="max")
