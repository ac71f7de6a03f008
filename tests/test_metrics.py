"""GTC, KNN-MSE and policy regret on synthetic data with known answers."""
import numpy as np
import pytest

from poar_lite.metrics import ground_truth_correlation, knn_mse, normalised_policy_regret, policy_regret


def test_gtc_is_one_for_a_permuted_scaled_copy_of_the_ground_truth():
    rng = np.random.default_rng(0)
    truth = rng.uniform(0, 4, (500, 4))
    states = np.column_stack([-3 * truth[:, 2] + 1, rng.normal(size=500), 0.5 * truth[:, 0], truth[:, 3],
                              truth[:, 1] * 2])
    gtc, per_dim = ground_truth_correlation(states, truth)
    assert gtc == pytest.approx(1.0)
    np.testing.assert_allclose(per_dim, 1.0)


def test_gtc_is_near_zero_for_noise():
    rng = np.random.default_rng(1)
    gtc, per_dim = ground_truth_correlation(rng.normal(size=(4000, 3)), rng.uniform(size=(4000, 2)))
    assert gtc < 0.05 and per_dim.shape == (2,)


def test_gtc_known_correlation_and_constant_columns():
    rng = np.random.default_rng(2)
    truth = rng.normal(size=(20000, 1))
    # r = 1 / sqrt(1 + 1) for x + independent noise of the same variance
    states = np.column_stack([truth[:, 0] + rng.normal(size=20000), np.full(20000, 0.1)])
    gtc, _ = ground_truth_correlation(states, truth)
    assert gtc == pytest.approx(1 / np.sqrt(2), abs=0.01)
    # a constant ground-truth coordinate (a target that never moves) counts as 0, not NaN
    gtc, per_dim = ground_truth_correlation(states, np.column_stack([truth, np.full(20000, 2.0)]))
    assert per_dim[1] == 0.0 and np.isfinite(gtc)


def test_knn_mse_known_answer_on_a_line():
    # frames on a line, 1 apart; with k=2 the neighbours of interior point i are i-1 and i+1: squared distance 1
    truth = np.arange(50, dtype=float)[:, None]
    states = 10 * truth
    assert knn_mse(states, truth, k=2) == pytest.approx((48 * 1 + 2 * (1 + 4) / 2) / 50)
    # a state unrelated to the ground truth gives a much larger error
    shuffled = np.random.default_rng(0).permutation(states)
    assert knn_mse(shuffled, truth, k=2) > 50


def test_knn_mse_excludes_the_frame_itself_even_with_duplicates():
    states = np.zeros((6, 2))  # every state identical: all others are equally near
    truth = np.array([[0.0], [0.0], [0.0], [0.0], [0.0], [3.0]])
    value = knn_mse(states, truth, k=5)
    # each frame's neighbours are the 5 others, whatever order the tree returns ties in
    assert value == pytest.approx((5 * 9 / 5 + 9) / 6)


def test_metrics_validate_inputs():
    with pytest.raises(ValueError, match="one row per frame"):
        ground_truth_correlation(np.zeros((5, 2)), np.zeros((4, 2)))
    with pytest.raises(ValueError, match="ground_truth holds NaN"):
        ground_truth_correlation(np.zeros((5, 2)), np.full((5, 2), np.nan))
    with pytest.raises(ValueError, match="states must be"):
        knn_mse(np.zeros((5, 2, 2)), np.zeros((5, 2)))
    with pytest.raises(ValueError, match="at least 6 frames"):
        knn_mse(np.zeros((5, 2)), np.zeros((5, 2)))
    with pytest.raises(ValueError, match="k must be"):
        knn_mse(np.zeros((5, 2)), np.zeros((5, 2)), k=0)


def test_policy_regret_known_areas():
    steps = np.array([0, 100, 200, 300])
    # a learner that reaches the target at step 200: triangle of height 250 and width 200
    returns = np.array([0.0, 125.0, 250.0, 250.0])
    assert policy_regret(steps, returns, 250) == pytest.approx(0.5 * 200 * 250)
    assert policy_regret(steps, np.full(4, 250.0), 250) == 0.0
    # twice as slow a reference: normalised regret 0.5
    reference = np.array([0.0, 62.5, 125.0, 187.5, 250.0, 250.0, 250.0])
    ref_steps = np.arange(0, 700, 100)
    assert normalised_policy_regret(steps, returns, ref_steps, reference, 250) == pytest.approx(0.5)


def test_policy_regret_validates_inputs():
    with pytest.raises(ValueError, match="same length"):
        policy_regret([0, 1, 2], [1, 2], 3)
    with pytest.raises(ValueError, match="finite"):
        policy_regret([0, 1], [1, np.inf], 3)
    with pytest.raises(ValueError, match="strictly increasing"):
        policy_regret([0, 2, 1], [1, 2, 3], 3)
    with pytest.raises(ValueError, match="at least 2 points"):
        policy_regret([0], [1], 3)
    with pytest.raises(ValueError, match="reference_steps and reference_returns must have the same length"):
        normalised_policy_regret([0, 1], [0, 0], [0, 1, 2], [0, 0], 3)
    with pytest.raises(ValueError, match="reference run's regret must be positive"):
        normalised_policy_regret([0, 1], [0, 0], [0, 1], [3, 3], 3)
