"""The self-predictive prior (``poar_lite.self_predictive``) against a hand computation, its moving-average target,
and its place in the SRL model, POAR and the decoupled baseline."""
import gymnasium as gym
import numpy as np
import pytest
import torch
import torch.nn.functional as F

from poar_lite.experiments.methods import make_model
from poar_lite.self_predictive import SelfPredictiveModel, centred, ema_update
from poar_lite.srl import SRLModel

ACTIONS = gym.spaces.Discrete(3)


def _model(horizon=3, target="ema", tau=0.9, width=4, state_dim=6):
    torch.manual_seed(0)
    encoder = torch.nn.Linear(5, state_dim)  # "frames" are 5-vectors here: phi is any module
    return encoder, SelfPredictiveModel(encoder, slice(1, 1 + width), ACTIONS, horizon=horizon, tau=tau,
                                        target=target, projection_dim=3)


def _by_hand(encoder, spr, frames, actions, mask):
    """The loss with explicit loops over sequences, starts and steps."""
    s = spr.state_slice
    with torch.no_grad():
        target_all = spr.target_projection(spr.target_encoder(frames)[..., s])
    target_all = target_all - target_all.reshape(-1, target_all.shape[-1]).mean(0)
    states = encoder(frames)
    n_seq, n_frames = frames.shape[:2]
    k = min(spr.horizon, n_frames - 1)
    rows, weights = [], []
    predicted_all = []
    for i in range(n_seq):
        for t in range(n_frames - 1 - k + 1):
            z, alive = states[i, t, s], 1.0
            for j in range(k):
                one_hot = F.one_hot(actions[i, t + j], 3).float()
                z = z + spr.transition(torch.cat([z, one_hot])[None])[0]
                alive *= float(mask[i, t + j])
                predicted_all.append(z)
                rows.append((i, t + j + 1))
                weights.append(alive)
    projected = spr.projection(torch.stack(predicted_all))
    prediction = spr.predictor(projected - projected.mean(0))
    losses = torch.stack([1 - F.cosine_similarity(prediction[r], target_all[i, f], dim=0)
                          for r, (i, f) in enumerate(rows)])
    weights = torch.tensor(weights)
    return (losses * weights).sum() / weights.sum()


def test_the_loss_by_hand_with_a_reset_cutting_the_rollout():
    encoder, spr = _model(horizon=3)
    frames = torch.randn(2, 6, 5)  # 2 sequences of T + 1 = 6 frames
    actions = torch.randint(0, 3, (2, 5))
    mask = torch.ones(2, 5, dtype=torch.bool)
    mask[1, 2] = False  # sequence 1 crosses a reset between frames 2 and 3
    got = spr.loss(encoder(frames), frames, actions, mask)
    torch.testing.assert_close(got, _by_hand(encoder, spr, frames, actions, mask))
    # the horizon is capped by the sequence: T = 1 predicts one step
    short = frames[:, :2]
    torch.testing.assert_close(spr.loss(encoder(short), short, actions[:, :1], mask[:, :1]),
                               _by_hand(encoder, spr, short, actions[:, :1], mask[:, :1]))


def test_the_moving_average_target_gets_no_gradient_and_moves_by_tau():
    encoder, spr = _model(tau=0.9)
    frames, actions = torch.randn(2, 5, 5), torch.randint(0, 3, (2, 4))
    spr.loss(encoder(frames), frames, actions).backward()
    assert all(p.grad is None for p in spr.target_encoder.parameters())
    assert encoder.weight.grad is not None and spr.projection[0].weight.grad is not None
    before = spr.target_encoder.weight.detach().clone()
    before_g = spr.target_projection[0].weight.detach().clone()
    with torch.no_grad():
        encoder.weight.add_(1.0)
        spr.projection[0].weight.add_(1.0)
    spr.update_target()
    torch.testing.assert_close(spr.target_encoder.weight, 0.9 * before + 0.1 * encoder.weight.detach())
    # the target projection g_target trails g the same way
    g, g_target = spr.projection[0].weight.detach(), spr.target_projection[0].weight
    torch.testing.assert_close(g_target, 0.9 * before_g + 0.1 * g)
    target, online = torch.nn.Linear(2, 2), torch.nn.Linear(2, 2)
    ema_update(target, online, 0.0)  # tau = 0 copies
    assert torch.equal(target.weight, online.weight)


def test_the_online_target_passes_gradients_both_ways():
    encoder, spr = _model(target="online")
    assert spr.target_encoder is None
    frames, actions = torch.randn(1, 4, 5), torch.randint(0, 3, (1, 3))
    states = encoder(frames)
    targets = spr.target_states(frames, states)
    assert targets.requires_grad
    torch.testing.assert_close(targets, centred(spr.projection(states[..., spr.state_slice])))


def test_bad_settings_name_their_field():
    with pytest.raises(ValueError, match="target"):
        _model(target="none")
    with pytest.raises(ValueError, match="tau"):
        _model(tau=1.0)
    with pytest.raises(ValueError, match="spr_horizon"):
        make_model("poar-split-spr", "poar_lite/MobileRobot-v0", spr_horizon=0)


def test_in_the_srl_model_pairs_and_sequences_agree_at_one_step():
    env = gym.make("poar_lite/MobileRobot-v0")
    torch.manual_seed(0)
    model = SRLModel(env.observation_space, env.action_space, "reward:1:4 self_predictive:1:8", spr={"horizon": 1})
    obs = torch.randint(0, 255, (3, 2, *env.observation_space.shape), dtype=torch.uint8)
    actions, rewards = torch.randint(0, 4, (3, 1)), torch.zeros(3, 1)
    _, from_sequences = model.loss_from_sequence(obs, actions, rewards)
    _, from_pairs = model.loss(obs[:, 0], actions[:, 0], rewards[:, 0], obs[:, 1])
    torch.testing.assert_close(from_pairs["self_predictive"], from_sequences["self_predictive"])
    before = model.self_predictive.target_encoder.state_dict()
    before = {k: v.clone() for k, v in before.items()}
    with torch.no_grad():
        for p in model.encoder.parameters():
            p.add_(0.1)
    model.after_step()
    assert any(not torch.equal(before[k], v) for k, v in model.self_predictive.target_encoder.state_dict().items())


@pytest.mark.parametrize("method", ["poar-split-spr", "poar-combined-spr", "decoupled-split-spr",
                                    "decoupled-combined-spr"])
def test_poar_and_decoupled_train_with_the_prior(method, tmp_path):
    small = dict(n_envs=2, n_steps=16, n_minibatches=2, n_epochs=1, checkpoint_every=0, seed=0)
    if method.startswith("decoupled"):
        small.update(pretrain_episodes=1, pretrain_steps=3, pretrain_batch_size=16)
    else:
        small.update(srl_window=8)
    model = make_model(method, "poar_lite/MobileRobot-v0", **small)
    target = model.srl.self_predictive.target_encoder
    before = [p.detach().clone() for p in target.parameters()]
    model.learn(32)
    assert any(not torch.equal(a, b) for a, b in zip(before, target.parameters()))
    if method.startswith("decoupled"):
        assert np.isfinite(model.pretrain_history["self_predictive"]).all()
