"""Offline SRL: random-policy collection with explicit episode ends, and training that learns something real."""
import gymnasium as gym
import numpy as np
import pytest
import torch

from poar_lite import SRLModel, Transitions, collect_random_transitions, ground_truth_correlation, train_srl
from poar_lite.srl_training import sample_windows


class _Recorder(gym.Wrapper):
    """Remembers every observation the env hands out, to check what the collector stored."""

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.log.append(("reset", obs))
        return obs, info

    def step(self, action):
        out = self.env.step(action)
        self.log.append(("step", out[0]))
        return out


def test_collect_marks_transitions_across_resets():
    env = _Recorder(gym.make("CartPole-v1"))
    env.log = []
    data = collect_random_transitions(env, 300, seed=0)
    assert isinstance(data, Transitions) and len(data) == 300
    assert data.obs.shape == (301, 4) and data.actions.shape == (300,) and data.actions.dtype == np.int64
    assert data.rewards.dtype == np.float32 and data.ground_truth.shape == (301, 4)
    n_resets = sum(kind == "reset" for kind, _ in env.log) - 1
    assert n_resets >= 5  # CartPole under a random policy falls every ~20 steps
    assert (~data.valid).sum() == n_resets == len(data.final_obs)
    np.testing.assert_array_equal(data.episode_starts[1:], ~data.valid)
    assert data.episode_starts[0]
    # frame t+1 is the step's observation, or after an episode end the next reset's; the last frame is kept aside
    events = env.log[1:]  # after the first reset
    expected = [events[i + 1][1] if i + 1 < len(events) and events[i + 1][0] == "reset" else obs
                for i, (kind, obs) in enumerate(events) if kind == "step"]
    np.testing.assert_array_equal(data.obs[1:], np.stack(expected))
    for t in data.final_obs:
        assert not data.valid[t]
    env.close()


def test_collect_is_deterministic_and_validates():
    a = collect_random_transitions("CartPole-v1", 200, seed=3)
    b = collect_random_transitions("CartPole-v1", 200, seed=3)
    c = collect_random_transitions("CartPole-v1", 200, seed=4)
    np.testing.assert_array_equal(a.obs, b.obs)
    np.testing.assert_array_equal(a.actions, b.actions)
    assert not np.array_equal(a.obs, c.obs)
    with pytest.raises(ValueError, match="n_steps"):
        collect_random_transitions("CartPole-v1", 0)
    with pytest.raises(ValueError, match="env_kwargs"):
        collect_random_transitions(gym.make("CartPole-v1"), 10, render_mode="rgb_array")


def test_collect_mobile_robot_pixels():
    data = collect_random_transitions("poar_lite/MobileRobot-v0", 120, seed=0, max_episode_steps=50)
    assert data.obs.shape == (121, 64, 64, 3) and data.obs.dtype == np.uint8
    assert data.ground_truth.shape == (121, 4)
    assert set(np.unique(data.rewards)) <= {-1.0, 0.0, 1.0}
    assert np.flatnonzero(~data.valid).tolist() == [49, 99]


def test_sample_windows_errors():
    rng = np.random.default_rng(0)
    assert sample_windows(100, 64, 8, rng).shape == (8,)
    with pytest.raises(ValueError, match="multiple of window"):
        sample_windows(100, 60, 8, rng)
    with pytest.raises(ValueError, match="window must be between"):
        sample_windows(5, 64, 8, rng)


LAYOUT = "autoencoder:1:4 reward:1:-1 inverse:1:2 forward:1:2"


def _cartpole_model(seed=0, cls=SRLModel):
    torch.manual_seed(seed)
    env = gym.make("CartPole-v1")
    return cls(env.observation_space, env.action_space, LAYOUT, reward_loss="mse")


class MaskSpy(SRLModel):
    """Checks that each window's mask is the validity of exactly the transitions inside it."""

    data = None
    masks: list

    def loss_from_sequence(self, obs_seq, actions, rewards, mask=None, domain_samples=None, **kwargs):
        self.masks.append(np.asarray(mask))
        for window_obs, window_mask in zip(np.asarray(obs_seq), np.asarray(mask)):
            start = int(np.flatnonzero((self.data.obs == window_obs[0]).all(1))[0])
            np.testing.assert_array_equal(window_mask, self.data.valid[start:start + len(window_mask)])
        return super().loss_from_sequence(obs_seq, actions, rewards, mask, domain_samples, **kwargs)


def test_train_srl_is_deterministic_and_masks_resets():
    data = collect_random_transitions("CartPole-v1", 400, seed=0)
    first = train_srl(_cartpole_model(), data, steps=5, batch_size=32, window=8, seed=1, progress_bar=False)
    again = train_srl(_cartpole_model(), data, steps=5, batch_size=32, window=8, seed=1, progress_bar=False)
    assert set(first) == {"total", "autoencoder", "reward", "inverse", "forward"}
    for name in first:
        assert first[name].shape == (5,)
        np.testing.assert_array_equal(first[name], again[name])

    model = _cartpole_model(cls=MaskSpy)
    model.data, model.masks = data, []
    spied = train_srl(model, data, steps=20, batch_size=32, window=8, seed=2, progress_bar=False)
    assert len(model.masks) == 20 and len(spied["total"]) == 20
    assert any((~m).any() for m in model.masks)  # some windows did cross a reset and were masked


def test_reconstruct_every_decodes_every_kth_frame_of_a_batch():
    data = collect_random_transitions("poar_lite/MobileRobot-v0", 40, seed=0, image_size=36)
    env = gym.make("poar_lite/MobileRobot-v0", image_size=36)
    torch.manual_seed(0)
    model = SRLModel(env.observation_space, env.action_space, "autoencoder:1:4 inverse:1:2")
    frames = torch.as_tensor(data.obs[:9])[None]  # one sequence of 9 frames
    actions, rewards = torch.as_tensor(data.actions[:8])[None], torch.as_tensor(data.rewards[:8])[None]
    _, every_second = model.loss_from_sequence(frames, actions, rewards, reconstruct_every=2)
    with torch.no_grad():
        decoded = model.decoder(model.encode(frames[0, ::2]))
    from poar_lite.autoencoder import reconstruction_loss
    torch.testing.assert_close(every_second["autoencoder"], reconstruction_loss(decoded, frames[0, ::2]))
    _, every_frame = model.loss_from_sequence(frames, actions, rewards)
    assert every_frame["autoencoder"] != every_second["autoencoder"]
    torch.testing.assert_close(every_frame["inverse"], every_second["inverse"])


# -- learning something real on MobileRobot -------------------------------------------------------------------------
# 4000 random-policy frames in 50-step episodes (80 targets rather than 16 for 250-step ones: GTC on the target
# coordinates needs the target to vary), at 36x36, the smallest size the encoder takes, to stay within budget
# (2500 steps of 64 transitions: ~70 s of CPU time; 75-95 s of wall time on a 2-core machine that others shared).
#
# Measured (torch 2.13 CPU), mean of the first vs the last 250 steps:
#   total 4.70 -> 0.49, autoencoder 0.063 -> 0.018, reward 0.366 -> 0.0035, inverse 1.396 -> 0.227,
#   forward 0.0186 -> 0.0013; GTC untrained 0.201, trained 0.585 (per coordinate 0.46 0.75 0.50 0.63).
# Model and batch seed 1 instead, 3000 steps: GTC 0.251 -> 0.611. With the actions shifted by one step (a broken
# alignment of a_t with (o_t, o_t+1)) the inverse loss only goes 1.39 -> 1.07 and GTC ends at 0.276: both tests fail.
TRAIN_LAYOUT = "autoencoder:1:6 reward:5:-1 inverse:2:4 forward:1:2"  # the paper's weights, a 12-dim state
TRAIN_STEPS = 2500


@pytest.fixture(scope="module")
def trained():
    data = collect_random_transitions("poar_lite/MobileRobot-v0", 4000, seed=0, image_size=36, max_episode_steps=50)
    env = gym.make("poar_lite/MobileRobot-v0", image_size=36)
    torch.manual_seed(0)
    model = SRLModel(env.observation_space, env.action_space, TRAIN_LAYOUT)
    untrained_gtc, _ = ground_truth_correlation(model.predict_states(data.obs), data.ground_truth)
    history = train_srl(model, data, steps=TRAIN_STEPS, batch_size=64, window=4, lr=1e-3, seed=0, progress_bar=False)
    trained_gtc, per_dim = ground_truth_correlation(model.predict_states(data.obs), data.ground_truth)
    return history, untrained_gtc, trained_gtc, per_dim


def test_every_prior_loss_goes_down(trained):
    history = trained[0]
    tenth = TRAIN_STEPS // 10
    for name, losses in history.items():
        first, last = losses[:tenth].mean(), losses[-tenth:].mean()
        print(f"{name}: {first:.4f} -> {last:.4f}")
        assert last < 0.6 * first, (name, first, last)  # every prior fell to <= 0.3x; a shifted inverse, 0.77x


def test_trained_encoder_correlates_with_ground_truth(trained):
    _, untrained_gtc, trained_gtc, per_dim = trained
    print(f"GTC untrained {untrained_gtc:.3f}, trained {trained_gtc:.3f} {np.round(per_dim, 2)}")
    assert trained_gtc > untrained_gtc + 0.2  # measured +0.38
    assert trained_gtc > 0.45  # measured 0.585; untrained encoders give 0.15-0.25
