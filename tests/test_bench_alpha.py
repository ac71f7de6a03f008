"""``bench/alpha.py`` at test size: its hooks read phi without changing the run, and alpha does what it should."""
import torch

from poar_lite.bench.alpha import PhiMoves, measure
from poar_lite.experiments.methods import make_model


def test_alpha_zero_leaves_phi_to_optimizer_2_and_alpha_one_moves_it_more_than_a_thousandth(small_poar):
    zero, small, one = (measure(alpha, "original", updates=2, steps=2 * 32, **small_poar) for alpha in (0, 1e-3, 1))
    assert len(zero) == len(small) == len(one) == 2
    assert all(row["rl"] == 0.0 and row["srl"] > 0 for row in zero)  # with alpha = 0 optimizer 1 does not hold phi
    assert all(row["rl"] > 0 and row["srl"] > 0 for row in small + one)
    assert sum(row["rl"] for row in one) > sum(row["rl"] for row in small)


def test_the_hooks_change_nothing(env_id, small_poar):
    def trained(hooked: bool):
        model = make_model("poar-split", env_id, alpha=1e-3, seed=0, **small_poar)
        if hooked:
            PhiMoves(model)
        model.learn(2 * 32)
        return [p.detach().clone() for p in model.srl.parameters()]

    assert all(torch.equal(a, b) for a, b in zip(trained(True), trained(False), strict=True))
