"""The random shift, DrAC's regularisers and the two augmented PPOs (``poar_lite.augmentation``), against hand
computations."""
import numpy as np
import pytest
import torch

from poar_lite.augmentation import (AugmentedPOARConfig, AugmentedPPOConfig, DrACPOAR, DrACPPO, NaiveAugmentedPPO,
                                    drac_regularisers, random_shift)


def _frames(B=3, H=6, W=5, C=3, dtype=torch.uint8):
    return torch.arange(B * H * W * C).reshape(B, H, W, C).remainder(251).to(dtype)


def test_shape_dtype_and_the_identity_at_shift_zero():
    frames = _frames()
    out = random_shift(frames, pad=2, shifts=torch.zeros(3, 2, dtype=torch.long))
    assert out.dtype == torch.uint8 and out.shape == frames.shape and torch.equal(out, frames)
    floats = _frames(dtype=torch.float32)
    assert random_shift(floats, pad=2, generator=torch.Generator().manual_seed(0)).dtype == torch.float32


def test_a_shift_by_hand_with_the_border_replicated():
    frame = torch.arange(12).reshape(1, 3, 4, 1)  # rows 0-3, 4-7, 8-11
    down_right = random_shift(frame, pad=1, shifts=torch.tensor([[1, 1]]))[0, :, :, 0]
    # output (i, j) = input (i - 1, j - 1), the index clamped at 0: the first row and column repeat the border
    assert down_right.tolist() == [[0, 0, 1, 2], [0, 0, 1, 2], [4, 4, 5, 6]]
    up_left = random_shift(frame, pad=2, shifts=torch.tensor([[-2, -1]]))[0, :, :, 0]
    assert up_left.tolist() == [[9, 10, 11, 11], [9, 10, 11, 11], [9, 10, 11, 11]]
    # the same as numpy's edge padding followed by a crop at offset (pad - dy, pad - dx)
    frames = _frames(B=4)
    shifts = torch.tensor([[1, -2], [0, 2], [-2, 0], [2, 2]])
    got = random_shift(frames, pad=2, shifts=shifts).numpy()
    for b, (dy, dx) in enumerate(shifts.tolist()):
        padded = np.pad(frames[b].numpy(), ((2, 2), (2, 2), (0, 0)), mode="edge")
        np.testing.assert_array_equal(got[b], padded[2 - dy:2 - dy + 6, 2 - dx:2 - dx + 5])


def test_every_shift_is_reachable_and_the_draw_is_seeded():
    frames = _frames(B=2000, H=9, W=9, C=1)
    seen = set()
    out = random_shift(frames, pad=2, generator=torch.Generator().manual_seed(1))
    for b in range(len(frames)):  # recover each frame's shift from where its pixel (4, 4) landed
        found = [(dy, dx) for dy in range(-2, 3) for dx in range(-2, 3) if out[b, 4 + dy, 4 + dx, 0] == frames[b, 4, 4, 0]]
        seen.update(found[:1])
    assert seen == {(dy, dx) for dy in range(-2, 3) for dx in range(-2, 3)}
    again = random_shift(frames, pad=2, generator=torch.Generator().manual_seed(1))
    assert torch.equal(out, again)
    with pytest.raises(ValueError, match="shifts"):
        random_shift(frames[:1], pad=1, shifts=torch.tensor([[2, 0]]))
    with pytest.raises(ValueError, match="pad"):
        random_shift(frames, pad=-1)


def test_drac_regularisers_by_hand_zero_under_the_identity_and_only_the_augmented_side_is_trained():
    logits = torch.tensor([[1.0, 0.0], [0.0, 2.0]], requires_grad=True)
    value = torch.tensor([1.0, -1.0], requires_grad=True)
    g_pi, g_v = drac_regularisers(logits, value, logits, value)
    assert g_pi.item() == pytest.approx(0.0, abs=1e-7) and g_v.item() == 0.0
    aug_logits = torch.tensor([[0.0, 0.0], [0.0, 0.0]], requires_grad=True)
    aug_value = torch.tensor([2.0, 1.0], requires_grad=True)
    g_pi, g_v = drac_regularisers(logits, value, aug_logits, aug_value)
    p = torch.softmax(logits.detach(), -1)
    kl = (p * (p.log() - np.log(0.5))).sum(-1).mean()
    assert g_pi.item() == pytest.approx(kl.item()) and g_v.item() == pytest.approx((1 + 4) / 2)
    (g_pi + g_v).backward()
    assert logits.grad is None and value.grad is None  # the true frame's outputs are targets
    assert aug_logits.grad.abs().sum() > 0 and aug_value.grad.tolist() == [1.0, 2.0]


def test_the_naive_ratio_is_not_one_before_the_first_step_and_drac_keeps_it(small):
    """At the first minibatch step pi = pi_old: PPO's ratio is exactly 1 on the frames the actions were taken on.
    The naive one compares pi(a|aug o) with pi_old(a|o), and is not."""
    env = "poar_lite/MobileRobot-v0"
    config = AugmentedPPOConfig(**{**small, "n_epochs": 1, "n_minibatches": 1, "shift_pad": 4})
    for cls, ratio_is_one in ((DrACPPO, True), (NaiveAugmentedPPO, False)):
        model = cls(env, config)
        rollout = model.collect_rollout()
        advantages, returns = model.advantages(rollout)
        batch = rollout.flat(advantages, returns)
        index = torch.arange(len(batch["actions"]))
        with torch.no_grad():
            logits, _, _ = model.agent(model.minibatch_obs(batch["obs"]))
            logp = torch.log_softmax(logits, -1).gather(1, batch["actions"][:, None]).squeeze(1)
        ratio = (logp - batch["logprobs"]).exp()
        assert torch.allclose(ratio, torch.ones_like(ratio), atol=1e-6) == ratio_is_one, cls.__name__
        model.learn(config.batch_size)
        assert np.isfinite(model.history[-1]["losses/policy_loss"])
    assert "losses/drac_policy" in DrACPPO(env, config).learn(config.batch_size).history[-1]


def test_augmentation_refuses_vector_observations(small):
    with pytest.raises(ValueError, match="pixels"):
        DrACPPO("poar_lite/MobileRobot-v0", AugmentedPPOConfig(**{**small, "env_kwargs": {"obs_mode": "state"}}))


def test_poar_with_drac_trains_and_keeps_the_rl_gradient_off_phi_at_alpha_zero(small_poar):
    """DrAC's terms are part of L_RL: at alpha = 0 they must not reach the encoder (L_RL stops at a detached
    state), at alpha > 0 they do; either way the heads see them, and a short run trains."""
    env = "poar_lite/MobileRobot-v0"
    for alpha, reaches_phi in ((0.0, False), (1e-3, True)):
        model = DrACPOAR(env, AugmentedPOARConfig(**{**small_poar, "alpha": alpha}, drac_coef=1.0))
        rollout = model.collect_rollout()
        batch = rollout.flat(*model.advantages(rollout))
        index = torch.arange(len(batch["actions"]))
        logits, value = model.agent.heads(model.srl.encoder(batch["obs"][index]).detach())
        loss, metrics = model.loss(logits, value, batch, index)
        loss.backward()
        assert metrics["losses/drac_value"] >= 0
        assert any(p.grad is not None for p in model.srl.encoder.parameters()) == reaches_phi, alpha
        assert all(p.grad is not None for p in model.agent.value_head.parameters())
    model.learn(small_poar["n_envs"] * small_poar["n_steps"])
    assert np.isfinite(model.history[-1]["losses/drac_policy"])


@pytest.mark.parametrize("cls", [DrACPPO, DrACPOAR])
def test_without_a_shift_drac_s_terms_vanish_so_they_read_the_rl_loss_s_own_frames(cls, small, small_poar):
    """With shift_pad = 0 the "shifted" frames are the true ones: if DrAC's terms read the frames of the rows that
    the RL loss is computed on (POAR gathers its minibatch from windows), G_pi and G_V are 0."""
    config = (AugmentedPPOConfig(**{**small, "shift_pad": 0}) if cls is DrACPPO
              else AugmentedPOARConfig(**{**small_poar, "shift_pad": 0}))
    model = cls("poar_lite/MobileRobot-v0", config).learn(config.batch_size)
    # both passes of phi see the same frames, so the terms come out exactly 0 on this CPU (the tolerance leaves room
    # for another CPU's float order); reading other rows' frames gives terms orders of magnitude above it
    assert model.history[-1]["losses/drac_policy"] == pytest.approx(0, abs=1e-10)
    assert model.history[-1]["losses/drac_value"] == pytest.approx(0, abs=1e-8)
