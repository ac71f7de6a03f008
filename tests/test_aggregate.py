"""The interquartile mean, stratified bootstrap intervals, probability of improvement and performance profiles
(``poar_lite.aggregate``): against hand computations, and against rliable where it installs."""
import numpy as np
import pytest

from poar_lite import aggregate


def test_iqm_is_the_mean_of_the_middle_half_of_all_runs_pooled():
    scores = {"a": np.array([0.0, 1.0, 2.0, 100.0]), "b": np.array([3.0, 4.0, 5.0, -50.0])}
    # pooled and sorted: -50 0 1 2 3 4 5 100; the middle half is 1 2 3 4
    assert aggregate.iqm(scores) == pytest.approx(2.5)


def test_bootstrap_interval_is_stratified_by_task():
    # each task has one value repeated: any resample that keeps each task's share gives the same IQM, so the
    # interval collapses to a point; an unstratified bootstrap would not
    scores = {"a": np.zeros(10), "b": np.ones(10)}
    low, high = aggregate.stratified_bootstrap_ci(scores, aggregate.iqm, reps=200)
    assert low == high == pytest.approx(aggregate.iqm(scores))


def test_bootstrap_interval_covers_the_estimate_and_narrows_with_more_runs():
    rng = np.random.default_rng(0)
    few = {"a": rng.normal(1.0, 0.3, 5), "b": rng.normal(0.5, 0.3, 5)}
    many = {"a": rng.normal(1.0, 0.3, 80), "b": rng.normal(0.5, 0.3, 80)}
    low, high = aggregate.stratified_bootstrap_ci(few, reps=500)
    assert low <= aggregate.iqm(few) <= high
    low_many, high_many = aggregate.stratified_bootstrap_ci(many, reps=500)
    assert high_many - low_many < high - low


def test_probability_of_improvement_counts_pairs_with_lower_regret_and_ties_half():
    x = {"a": np.array([1.0, 2.0]), "b": np.array([0.0])}
    y = {"a": np.array([2.0, 3.0]), "b": np.array([1.0])}
    # task a: pairs (1,2) (1,3) (2,2) (2,3) -> 1 + 1 + 0.5 + 1 = 3.5 of 4; task b: 1 of 1
    assert aggregate.probability_of_improvement(x, y) == pytest.approx((3.5 / 4 + 1.0) / 2)
    assert aggregate.probability_of_improvement(y, x) == pytest.approx(1 - (3.5 / 4 + 1.0) / 2)
    assert aggregate.probability_of_improvement(x, x) == pytest.approx(0.5)


def test_improvement_interval_excludes_one_half_only_when_the_runs_differ():
    rng = np.random.default_rng(1)
    better = {"a": rng.normal(0.3, 0.1, 10), "b": rng.normal(0.3, 0.1, 10)}
    worse = {"a": rng.normal(1.0, 0.1, 10), "b": rng.normal(1.0, 0.1, 10)}
    same = {"a": rng.normal(1.0, 0.1, 10), "b": rng.normal(1.0, 0.1, 10)}
    low, high = aggregate.improvement_ci(better, worse, reps=300)
    assert low > 0.5
    low, high = aggregate.improvement_ci(same, worse, reps=300)
    assert low < 0.5 < high


def test_performance_profile_weights_each_task_equally():
    scores = {"a": np.array([0.1, 0.2, 0.9, 1.5]), "b": np.array([0.5, 2.0])}
    profile = aggregate.performance_profile(scores, [0.0, 0.5, 1.0, 3.0])
    np.testing.assert_allclose(profile, [0.0, (0.5 + 0.5) / 2, (0.75 + 0.5) / 2, 1.0])
    low, high = aggregate.profile_ci(scores, [0.0, 0.5, 3.0], reps=100)
    assert np.all(low <= high) and low[-1] == high[-1] == 1.0


@pytest.mark.parametrize("bad, field", [({}, "empty"), ({"a": np.zeros((2, 2))}, "scores\\['a'\\]"),
                                        ({"a": np.array([np.nan])}, "NaN")])
def test_bad_scores_name_what_is_wrong(bad, field):
    with pytest.raises(ValueError, match=field):
        aggregate.iqm(bad)


def test_no_common_task_is_an_error():
    with pytest.raises(ValueError, match="share no task"):
        aggregate.probability_of_improvement({"a": np.ones(2)}, {"b": np.ones(2)})


def test_agrees_with_rliable():
    """rliable reads higher as better: it gets the negated regrets, one column per task."""
    rliable_metrics = pytest.importorskip("rliable.metrics")
    rliable_library = pytest.importorskip("rliable.library")
    rng = np.random.default_rng(2)
    x = {"a": rng.normal(0.5, 0.2, 10), "b": rng.normal(0.8, 0.3, 10)}
    y = {"a": rng.normal(0.7, 0.2, 10), "b": rng.normal(0.9, 0.3, 10)}
    matrix = lambda s: -np.stack([s["a"], s["b"]], axis=1)  # noqa: E731  (runs, tasks), higher is better
    assert aggregate.iqm(x) == pytest.approx(-rliable_metrics.aggregate_iqm(matrix(x)))
    assert aggregate.probability_of_improvement(x, y) == pytest.approx(
        rliable_metrics.probability_of_improvement(matrix(x), matrix(y)))
    taus = np.linspace(0, 2, 9)
    ours = aggregate.performance_profile(x, taus)
    theirs, _ = rliable_library.create_performance_profile({"x": matrix(x)}, -taus)
    # rliable counts score > tau; with continuous scores no run sits on a threshold, so <= and > agree
    np.testing.assert_allclose(ours, theirs["x"])
    intervals = rliable_library.get_interval_estimates({"x": matrix(x)}, lambda s: np.array(
        [rliable_metrics.aggregate_iqm(s)]), reps=4000)[1]["x"][:, 0]
    low, high = aggregate.stratified_bootstrap_ci(x, reps=4000)
    assert -intervals[1] == pytest.approx(low, abs=0.03) and -intervals[0] == pytest.approx(high, abs=0.03)


def test_the_pairwise_probability_is_the_mann_whitney_statistic_ties_included():
    """P(X < Y) on one task, counted over pairs, equals scipy's U of (y, x) over n m exactly, with ties."""
    from scipy import stats

    from poar_lite.aggregate import probability_of_improvement

    rng = np.random.default_rng(3)
    for n, m in ((10, 10), (3, 7), (1, 5)):
        x, y = rng.integers(0, 6, n).astype(float), rng.integers(0, 6, m).astype(float)  # many ties
        expected = stats.mannwhitneyu(y, x, alternative="two-sided").statistic / (n * m)
        assert probability_of_improvement({"t": x}, {"t": y}) == expected


def test_the_iqm_is_scipys_trimmed_mean_bit_for_bit():
    """``iqm`` partitions and averages as scipy's trim_mean does (without its per-call checks): the same float,
    ties and every length from 1 on included, so the intervals built on it did not move."""
    from scipy import stats

    rng = np.random.default_rng(0)
    for n in range(1, 40):
        for values in (rng.normal(size=n), rng.integers(0, 3, n).astype(float), np.round(rng.random(n), 1)):
            assert aggregate.iqm({"task": values}) == float(stats.trim_mean(values, 0.25))
    split = {"a": rng.normal(size=7), "b": rng.normal(size=10)}
    assert aggregate.iqm(split) == float(stats.trim_mean(np.concatenate([split["a"], split["b"]]), 0.25))
