"""MMD^2 against a direct pairwise computation, and its basic properties."""
import math

import pytest
import torch

from poar_lite.mmd import DEFAULT_BANDWIDTHS, ORIGINAL_BANDWIDTHS, gaussian_kernel_matrix, mmd2


def _kernel(a, b, bandwidths):
    d2 = sum((ai - bi) ** 2 for ai, bi in zip(a, b))
    return sum(math.exp(-d2 / (2 * s * s)) for s in bandwidths)


def _mmd2_loops(x, y, bandwidths, unbiased):
    """The textbook estimators written as plain double loops over samples."""
    x, y = x.tolist(), y.tolist()
    n, m = len(x), len(y)
    xx = sum(_kernel(x[i], x[j], bandwidths) for i in range(n) for j in range(n) if not (unbiased and i == j))
    yy = sum(_kernel(y[i], y[j], bandwidths) for i in range(m) for j in range(m) if not (unbiased and i == j))
    xy = sum(_kernel(x[i], y[j], bandwidths) for i in range(n) for j in range(m))
    pairs_x = n * (n - 1) if unbiased else n * n
    pairs_y = m * (m - 1) if unbiased else m * m
    return xx / pairs_x + yy / pairs_y - 2 * xy / (n * m)


@pytest.mark.parametrize("unbiased", [False, True])
@pytest.mark.parametrize("bandwidths", [DEFAULT_BANDWIDTHS, (0.3,), (0.5, 2.0)])
def test_mmd_matches_double_loop(unbiased, bandwidths):
    gen = torch.Generator().manual_seed(1)
    x = torch.randn(6, 3, generator=gen, dtype=torch.float64)
    y = torch.randn(4, 3, generator=gen, dtype=torch.float64) * 1.5 + 0.4
    expected = _mmd2_loops(x, y, bandwidths, unbiased)
    assert mmd2(x, y, bandwidths, unbiased=unbiased).item() == pytest.approx(expected, rel=1e-10, abs=1e-12)


def test_kernel_matrix_entries():
    x, y = torch.tensor([[0.0, 0.0], [1.0, 0.0]]), torch.tensor([[0.0, 2.0]])
    k = gaussian_kernel_matrix(x, y, (1.0,))
    torch.testing.assert_close(k, torch.tensor([[math.exp(-2.0)], [math.exp(-2.5)]]))


def test_original_bandwidths_reproduce_the_variance_convention():
    # the original code wrote exp(-d^2 / (2 sigma)) with sigma from 1e-6 to 1e6: sigma there is a variance
    x, y = torch.tensor([[0.0]]), torch.tensor([[3.0]])
    variances = (1e-6, 1e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1, 5, 10, 15, 20, 25, 30, 35, 100, 1e3, 1e4, 1e5, 1e6)
    expected = sum(math.exp(-9.0 / (2 * v)) for v in variances)
    assert len(ORIGINAL_BANDWIDTHS) == 19
    assert gaussian_kernel_matrix(x, y, ORIGINAL_BANDWIDTHS).item() == pytest.approx(expected, rel=1e-6)


def test_mmd_is_zero_for_identical_sets():
    x = torch.rand(50, 2) * 4
    assert mmd2(x, x.clone()).item() == 0.0


def test_mmd_grows_with_shift():
    gen = torch.Generator().manual_seed(0)
    x = torch.rand(200, 2, generator=gen) * 4
    y = torch.rand(200, 2, generator=gen) * 4
    values = [mmd2(x, y + shift).item() for shift in (0.0, 0.2, 0.5, 1.0, 2.0, 4.0)]
    assert all(a < b for a, b in zip(values, values[1:])), values
    # the biased estimate of two samples of one distribution is small but not 0 (the i = j terms)
    assert values[-1] > 10 * values[0]


def test_mmd_has_a_gradient_pulling_the_sets_together():
    x = (torch.rand(64, 2) + 1.0).requires_grad_(True)
    y = torch.rand(64, 2)
    mmd2(x, y).backward()
    assert x.grad is not None and torch.isfinite(x.grad).all() and x.grad.abs().sum() > 0
    with torch.no_grad():
        moved = x - 0.05 * x.grad / x.grad.norm()
    assert mmd2(moved, y) < mmd2(x, y)


def test_unbiased_mmd_differs_and_is_small_for_same_distribution():
    gen = torch.Generator().manual_seed(3)
    x, y = torch.randn(300, 2, generator=gen), torch.randn(300, 2, generator=gen)
    biased, unbiased = mmd2(x, y).item(), mmd2(x, y, unbiased=True).item()
    assert unbiased < biased
    assert abs(unbiased) < 0.02


@pytest.mark.parametrize("x, y, bandwidths, unbiased, message", [
    (torch.zeros(4, 2), torch.zeros(4, 3), DEFAULT_BANDWIDTHS, False, "same number of dims"),
    (torch.zeros(4), torch.zeros(4, 1), DEFAULT_BANDWIDTHS, False, "x must be"),
    (torch.zeros(1, 2), torch.zeros(4, 2), DEFAULT_BANDWIDTHS, True, "at least 2 samples"),
    (torch.zeros(4, 2), torch.zeros(4, 2), (), False, "bandwidths"),
    (torch.zeros(4, 2), torch.zeros(4, 2), (1.0, -0.5), False, "bandwidths"),
])
def test_mmd_bad_input_is_named(x, y, bandwidths, unbiased, message):
    with pytest.raises(ValueError, match=message):
        mmd2(x, y, bandwidths, unbiased=unbiased)
