"""The learners end to end: every method by name, the decoupled baseline's frozen encoder, bfloat16, the speed
benchmark's turn-taking. Small settings, seconds each."""
import copy

import gymnasium as gym
import numpy as np
import pytest
import torch

from poar_lite import METHODS, POAR, PPO, Decoupled, DecoupledConfig, POARConfig, PPOConfig, decoupled, make_model
from poar_lite.envs.mobile_robot import MobileRobotEnv
from poar_lite.srl_training import collect_random_transitions


def method_overrides(method, small, small_poar, small_decoupled):
    """Test-sized config fields for a method of ``METHODS``."""
    if method.startswith("poar"):
        overrides = small_poar
    elif method.startswith("decoupled"):
        overrides = small_decoupled
    else:
        overrides = small
    if method.endswith("combined"):
        overrides.pop("layout")  # the method's own, on a 230-dim state
    if method == "ppo-gt":
        overrides["env_kwargs"] = {}  # vectors: no image size
    return overrides


#: the course's own learners (the SB3 baselines have tests/test_baselines.py)
OURS = [name for name, (cls, *_) in METHODS.items() if not getattr(cls, "algorithm", "").startswith(("a2c", "ppo-lstm"))]


@pytest.mark.parametrize("method", OURS)
def test_every_method_runs(env_id, method, small, small_poar, small_decoupled):
    model = make_model(method, env_id, **method_overrides(method, small, small_poar, small_decoupled)).learn(2 * 32)
    assert isinstance(model, METHODS[method][0])
    assert model.update == 2 and len(model.history) == 2
    assert all(np.isfinite(v) for k, v in model.history[-1].items() if k.startswith(("losses/", "srl/")))
    returns = model.evaluate(1)
    assert returns.shape == (1,) and np.isfinite(returns).all()
    if isinstance(model, Decoupled):
        assert model.pretrained and len(model.pretrain_history["total"]) == 3


def test_the_decoupled_encoder_does_not_change_during_ppo(env_id, small_decoupled, tmp_path):
    """After its SRL stage phi is frozen: PPO moves the heads and not one bit of the encoder."""
    model = Decoupled(env_id, DecoupledConfig(**small_decoupled), run_dir=tmp_path)
    untrained = copy.deepcopy(model.srl.encoder.state_dict())
    model.pretrain()
    pretrained = copy.deepcopy(model.srl.encoder.state_dict())
    assert any(not torch.equal(untrained[k], pretrained[k]) for k in untrained)  # the SRL stage trained phi
    heads = copy.deepcopy({"policy": model.agent.policy_head.state_dict(), "value": model.agent.value_head.state_dict()})
    frames = model.next_obs.clone()
    with torch.no_grad():
        states = model.agent(frames)[2]
    model.learn(3 * model.config.batch_size)
    assert model.update == 3 and len(model.pretrain_history["total"]) == 3  # pretrained once, not again
    after = model.srl.encoder.state_dict()
    assert after.keys() == pretrained.keys()
    for name, value in pretrained.items():
        assert torch.equal(after[name], value), name
    with torch.no_grad():
        assert torch.equal(model.agent(frames)[2], states)
    for name, head in (("policy", model.agent.policy_head), ("value", model.agent.value_head)):
        assert any(not torch.equal(heads[name][k], v) for k, v in head.state_dict().items()), name
    # the policy's encoder is the SRL model's, and a loaded model keeps it frozen and pretrained
    loaded = Decoupled.load(tmp_path)
    assert loaded.pretrained and not any(p.requires_grad for p in loaded.srl.encoder.parameters())
    for name, value in loaded.srl.encoder.state_dict().items():
        assert torch.equal(value, pretrained[name]), name


def test_standardised_decoupled_states_come_from_the_pretraining_frames(env_id, small_decoupled, tmp_path,
                                                                         monkeypatch):
    """``normalize_states``: PPO's heads see clip((phi(o) - mean) / std, -10, 10), mean and std over every
    ``STATISTICS_STRIDE``-th pretraining frame, kept by a checkpoint; without it, the raw state and no new buffers
    (the paper tier's checkpoints still load)."""
    collected = {}

    def spy(*args, **kwargs):
        collected["data"] = collect_random_transitions(*args, **kwargs)
        return collected["data"]

    model = Decoupled(env_id, DecoupledConfig(**small_decoupled, normalize_states=True), run_dir=tmp_path)
    monkeypatch.setattr("poar_lite.decoupled.collect_random_transitions", spy)
    model.learn(model.config.batch_size)
    raw = torch.as_tensor(model.srl.predict_states(collected["data"].obs[::decoupled.STATISTICS_STRIDE]))
    mean, std = raw.mean(0), raw.std(0)
    frames = model.next_obs.clone()
    with torch.no_grad():
        by_hand = ((model.srl.encoder(frames) - mean) / std).clamp(-10, 10)
        torch.testing.assert_close(model.agent.encoder(frames), by_hand)
        standardised = model.agent.encoder(torch.as_tensor(collected["data"].obs[::decoupled.STATISTICS_STRIDE]))
    torch.testing.assert_close(standardised.mean(0), torch.zeros(model.config.state_dim), atol=1e-4, rtol=0)
    loaded = Decoupled.load(tmp_path)
    with torch.no_grad():
        assert torch.equal(loaded.agent.encoder(frames), model.agent.encoder(frames))
    plain = Decoupled(env_id, DecoupledConfig(**small_decoupled))
    assert not any("state_mean" in key for key in plain.agent.state_dict())


class CountingMobileRobot(MobileRobotEnv):
    """MobileRobot that counts the steps taken in all its instances."""

    steps = 0

    def step(self, action):
        CountingMobileRobot.steps += 1
        return super().step(action)


gym.register("tests/CountingMobileRobot-v0", entry_point=CountingMobileRobot, max_episode_steps=250)


def test_the_srl_stage_collects_pretrain_episodes_episodes(small_decoupled):
    config = DecoupledConfig(**{**small_decoupled, "pretrain_episodes": 2,
                                "env_kwargs": {"image_size": 36, "max_episode_steps": 20}})
    model = Decoupled("tests/CountingMobileRobot-v0", config)
    CountingMobileRobot.steps = 0
    model.pretrain()
    assert CountingMobileRobot.steps == 2 * 20


def test_bfloat16_runs_the_pixel_networks_in_bfloat16_and_keeps_float32_weights(env_id, small_poar):
    """precision="bfloat16": encoder and decoder compute under autocast, everything stored stays float32, the
    states differ from float32's but by less than 3% (bfloat16 keeps ~3 significant digits), and a
    POAR update trains (weights move, losses finite)."""
    model = POAR(env_id, POARConfig(**small_poar, precision="bfloat16"))
    twin = POAR(env_id, POARConfig(**small_poar))  # float32, the same seed: the same weights
    assert model.srl.encoder.precision == "bfloat16" and model.srl.decoder.precision == "bfloat16"
    assert twin.srl.encoder.precision == "float32"
    obs = model.next_obs
    with torch.no_grad():
        state_bf16, state_fp32 = model.srl.encoder(obs), twin.srl.encoder(obs)
    assert state_bf16.dtype == torch.float32
    assert 0 < (state_bf16 - state_fp32).norm() / state_fp32.norm() < 0.03
    before = copy.deepcopy(model.srl.state_dict())
    model.learn(32)
    assert all(np.isfinite(v) for k, v in model.history[-1].items() if k.startswith(("losses/", "srl/")))
    after = model.srl.state_dict()
    assert all(t.dtype == torch.float32 for t in after.values())
    assert any(not torch.equal(before[k], after[k]) for k in before)
    assert all(s["exp_avg"].dtype == torch.float32 for s in model.optimizers["srl"].state.values())


def test_the_speed_benchmark_trains_one_iteration_per_call_and_takes_turns(env_id, small):
    """bench/rl.py times one iteration per call (a learn() whose callback stops it, then continues the same run),
    and times every learner once per round after one warm-up iteration, in an order that rotates by round."""
    from poar_lite.bench import rl

    steps, train = rl.ours(PPO, PPOConfig(**small), env_id)
    assert steps == 32
    model = train()
    assert model.update == 1 and model.global_step == 32
    assert train() is model and model.update == 2 and model.global_step == 64 and len(model.history) == 2

    calls = []
    fake = {key: (key, 100, lambda key=key: calls.append(key)) for key in "abc"}
    rounds = rl.time_rounds(fake, 3)
    assert calls == list("abc") + list("abc") + list("bca") + list("cab")
    assert len(rounds) == 3 and all(set(r) == set("abc") and min(r.values()) > 0 for r in rounds)


def vec_env_36(env_id):
    """A named vector env whose kwargs (36x36 pictures) are not in the learner's config."""
    return gym.make_vec(env_id, num_envs=2, vectorization_mode="sync",
                        vector_kwargs={"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP}, image_size=36)


def test_a_model_built_from_a_named_vector_env_evaluates_on_that_env(env_id, small):
    model = PPO(vec_env_36(env_id), PPOConfig(**{**small, "env_kwargs": {}}))
    assert model.evaluate(1).shape == (1,)


def test_a_model_built_from_a_named_vector_env_loads_back(env_id, small, tmp_path):
    model = PPO(vec_env_36(env_id), PPOConfig(**{**small, "env_kwargs": {}}))
    path = model.save(tmp_path / "model.pt")
    assert PPO.load(path, env=vec_env_36(env_id)).update == 0  # with the env given again it works
    loaded = PPO.load(path)
    assert loaded.envs.single_observation_space == model.envs.single_observation_space


def test_episode_statistics_come_from_gymnasiums_wrapper_and_sum_the_rewards_trained_on(small):
    """The logged returns are RecordEpisodeStatistics' sums of the float32 rewards in the rollout (circling's
    rewards are not whole numbers), and a vector env that has the wrapper already is not wrapped twice."""
    from gymnasium.wrappers.vector import RecordEpisodeStatistics

    env_kwargs = {"obs_mode": "state", "max_episode_steps": 6}
    model = PPO("poar_lite/OmniRobotCircle-v0", PPOConfig(**{**small, "env_kwargs": env_kwargs})).learn(32)
    assert isinstance(model.envs, RecordEpisodeStatistics)
    rollout = model.last_rollout  # 16 steps of 2 envs from their first reset: episodes end at steps 6 and 12
    def episode_return(rewards):  # step by step in float64, as an episode's return accumulates
        total = 0.0
        for reward in rewards.tolist():
            total += reward
        return total

    by_hand = [episode_return(rollout.env_rewards[start:start + 6, env]) for env in range(2) for start in (0, 6)]
    assert not all(r == round(r) for r in by_hand)
    row = model.history[0]
    assert row["charts/episodes"] == 4
    assert row["charts/episodic_return"] == np.mean(by_hand)
    assert list(model.episode_stats.return_queue) == [by_hand[0], by_hand[2], by_hand[1], by_hand[3]]
    np.testing.assert_array_equal(model.episode_stats.episode_lengths, [4, 4])  # steps 12-15 of the third

    wrapped = RecordEpisodeStatistics(gym.make_vec(
        "poar_lite/OmniRobotCircle-v0", num_envs=2, vectorization_mode="sync", obs_mode="state",
        vector_kwargs={"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP}))
    assert PPO(wrapped, PPOConfig(**{**small, "env_kwargs": {}})).envs is wrapped
