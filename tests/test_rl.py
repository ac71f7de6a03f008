"""PPO, POAR and the decoupled baseline: losses, schedules, alpha, checkpoints. Small settings, a few seconds each."""
import copy

import numpy as np
import pytest
import torch

from poar_lite.decoupled import Decoupled
from poar_lite.methods import METHODS, make_model, method_config
from poar_lite.poar import POAR, POARConfig
from poar_lite.ppo import PPO, PPOConfig
from poar_lite.schedules import rl_learning_rate, srl_learning_rate
from poar_lite.training import NonFiniteLossError

ENV = "poar_lite/MobileRobot-v0"
SMALL = dict(n_envs=2, n_steps=16, n_minibatches=2, n_epochs=2, env_kwargs={"image_size": 36}, checkpoint_every=0)
SMALL_POAR = dict(SMALL, srl_window=4, layout="autoencoder:1:8 reward:1:-1 inverse:1:4 forward:1:4")


def test_gae_bootstraps_truncation_but_not_termination():
    gamma, lam = 0.9, 0.8
    values = torch.tensor([[1.0], [2.0], [3.0]])
    last_value = torch.tensor([4.0])
    rewards = torch.tensor([[1.0], [0.0], [1.0]])
    done = torch.tensor([[False], [True], [False]])
    adv, ret = PPO.gae(rewards, values, done, last_value, gamma, lam)
    # by hand, backwards: t=2 continues into last_value; t=1 ends an episode; t=0 continues into t=1
    d2 = 1 + gamma * 4 - 3
    d1 = 0 - 2  # done: no bootstrap from the next (new-episode) frame
    d0 = 1 + gamma * 2 - 1
    expected = torch.tensor([[d0 + gamma * lam * d1], [d1], [d2]])
    torch.testing.assert_close(adv, expected)
    torch.testing.assert_close(ret, expected + values)


def test_truncated_steps_get_the_value_of_their_final_observation():
    model = PPO(ENV, PPOConfig(**{**SMALL, "n_steps": 250, "n_minibatches": 2}))
    rollout = model._collect_rollout()
    last = 249  # every env's episode is cut by the time limit at its 250th step
    assert rollout["done"][last].all() and not rollout["terminated"][last].any()
    bootstrap = rollout["rewards"][last] - rollout["env_rewards"][last]
    assert torch.all(bootstrap != 0)
    torch.testing.assert_close(rollout["rewards"][:last], rollout["env_rewards"][:last])


def test_ppo_loss_clips_the_ratio():
    model = PPO(ENV, PPOConfig(**SMALL, norm_adv=False))  # one sample: normalising it would divide by 0
    logits = torch.tensor([[2.0, 0.0, 0.0, 0.0]], requires_grad=True)
    old = torch.log_softmax(torch.zeros(1, 4), -1)[:, 0]  # the old policy was uniform: ratio ~ 2.2 > 1.2
    loss, metrics = model.ppo_loss(logits, torch.zeros(1), torch.tensor([0]), old, torch.zeros(1),
                                   torch.tensor([1.0]), torch.zeros(1))
    loss.backward()
    assert metrics["losses/clipfrac"] == 1.0
    # clipped on the winning side: only the entropy term still pushes the logits
    entropy_only = torch.tensor([[2.0, 0.0, 0.0, 0.0]], requires_grad=True)
    logp = torch.log_softmax(entropy_only, -1)
    (model.config.ent_coef * (logp.exp() * logp).sum()).backward()
    torch.testing.assert_close(logits.grad, entropy_only.grad)


def test_schedules():
    assert rl_learning_rate(1.0, 1, 10) == 1.0 and rl_learning_rate(1.0, 10, 10) == pytest.approx(0.1)
    code = [srl_learning_rate("code", 5e-4, n, 100, 20.0, rl_learning_rate(2.5e-4, n, 100)) for n in range(1, 101)]
    paper = [srl_learning_rate("paper", 5e-4, n, 100, 20.0) for n in range(1, 101)]
    assert code[0] == pytest.approx(5e-4) and all(b <= a for a, b in zip(code, code[1:]))
    assert code[10] == pytest.approx(5e-4 * np.exp(-2.0))
    assert code[-1] == pytest.approx(0.001 * 2.5e-4 / 100)  # the floor 0.001 lr1
    assert paper[0] == pytest.approx(5e-4 * 0.001) and paper[-1] > 100 * paper[0]  # the printed formula grows
    with pytest.raises(ValueError, match="schedule"):
        srl_learning_rate("cosine", 1e-3, 1, 10)


def _one_window_batch(model):
    rollout = model._collect_rollout()
    advantages, returns = model._advantages(rollout)
    batch = model._flat_batch(rollout, advantages, returns)
    env, start = next(iter(model._window_minibatches()))
    return rollout, batch, env, start


@pytest.mark.parametrize("alpha", [0.01, 0.5])
def test_alpha_scales_the_rl_gradient_on_the_shared_encoder_exactly(alpha, monkeypatch):
    model = POAR(ENV, POARConfig(**SMALL_POAR, alpha=alpha, max_grad_norm=1e9))  # no clipping in this test
    rollout, batch, env, start = _one_window_batch(model)
    # the raw RL gradient on phi, from a copy
    twin = copy.deepcopy(model)
    twin.config = POARConfig(**SMALL_POAR, alpha=1.0, max_grad_norm=1e9)
    captured = {}
    monkeypatch.setattr(twin.optimizers["rl"], "step", lambda: captured.update(
        raw=[p.grad.clone() for p in twin.shared]))
    monkeypatch.setattr(twin.optimizers["srl"], "step", lambda: None)
    twin._joint_step(env, start, batch, rollout)
    monkeypatch.setattr(model.optimizers["rl"], "step", lambda: captured.update(
        scaled=[p.grad.clone() for p in model.shared]))
    monkeypatch.setattr(model.optimizers["srl"], "step", lambda: captured.update(
        srl=[p.grad.clone() for p in model.shared]))
    model._joint_step(env, start, batch, rollout)
    for raw, scaled in zip(captured["raw"], captured["scaled"]):
        torch.testing.assert_close(scaled, alpha * raw)
    assert any(not torch.allclose(s, r) for s, r in zip(captured["srl"], captured["scaled"]))


def test_alpha_zero_keeps_the_rl_loss_off_the_encoder():
    layout = "autoencoder:0:8 reward:0:-1 inverse:0:4 forward:0:4"  # no SRL signal at all
    frozen = POAR(ENV, POARConfig(**{**SMALL_POAR, "layout": layout}, alpha=0.0))
    moved = POAR(ENV, POARConfig(**{**SMALL_POAR, "layout": layout}, alpha=1.0))
    for model, should_move in ((frozen, False), (moved, True)):
        before = [p.detach().clone() for p in model.shared]
        model.learn(model.config.batch_size)
        changed = any(not torch.equal(b, p) for b, p in zip(before, model.shared))
        assert changed == should_move
    encoder_ids = {id(p) for p in frozen.shared}
    assert not any(id(p) in encoder_ids for g in frozen.optimizers["rl"].param_groups for p in g["params"])


@pytest.mark.parametrize("cls,config", [(PPO, PPOConfig(**SMALL)), (POAR, POARConfig(**SMALL_POAR))])
def test_resume_equals_uninterrupted(cls, config, tmp_path):
    total = 4 * config.batch_size
    straight = cls(ENV, config).learn(total)
    stopped = cls(ENV, config, run_dir=tmp_path).learn(total, callback=lambda m: m.update < 2)
    assert stopped.update == 2
    # pretend the first session trained for 1000 s: the resumed clock must go on from there, not restart at 0
    ckpt = torch.load(tmp_path / "checkpoint.pt", weights_only=True)
    ckpt["history"] = [{**row, "time_s": row["time_s"] + 1000.0} for row in ckpt["history"]]
    torch.save(ckpt, tmp_path / "checkpoint.pt")
    resumed = cls.load(tmp_path / "checkpoint.pt").learn(total)
    assert [r["global_step"] for r in resumed.history] == [r["global_step"] for r in straight.history]
    assert all(row["time_s"] > 1000.0 for row in resumed.history[2:]), "time_s restarted at the resume"
    for a, b in zip(straight.history, resumed.history):
        for key in a:
            if key.startswith(("losses/", "srl/", "charts/episodic")):
                np.testing.assert_equal(a[key], b[key], err_msg=key)
    for p, q in zip(straight.policy.parameters(), resumed.policy.parameters()):
        torch.testing.assert_close(p, q, rtol=0, atol=0)


def test_interrupt_leaves_a_checkpoint_of_the_last_complete_iteration(tmp_path):
    model = PPO(ENV, PPOConfig(**SMALL), run_dir=tmp_path)

    def interrupt(m):
        if m.update == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        model.learn(10 * model.config.batch_size, callback=interrupt)
    resumed = PPO.load(tmp_path / "checkpoint.pt")
    assert resumed.update == 3 and (tmp_path / "metrics.csv").is_file()
    resumed.learn(10 * model.config.batch_size)
    assert resumed.update == 10


def test_non_finite_loss_stops_with_the_last_good_checkpoint(tmp_path, monkeypatch):
    model = PPO(ENV, PPOConfig(**SMALL), run_dir=tmp_path)
    real_loss = model.ppo_loss

    def poisoned(*args):
        loss, metrics = real_loss(*args)
        return (loss * float("nan") if model.update >= 2 else loss), metrics

    monkeypatch.setattr(model, "ppo_loss", poisoned)
    with pytest.raises(NonFiniteLossError, match="PPO loss"):
        model.learn(5 * model.config.batch_size)
    kept = PPO.load(tmp_path / "checkpoint.pt")
    assert kept.update == 2
    assert all(torch.isfinite(p).all() for p in kept.policy.parameters())


def test_save_load_round_trip_and_bad_files(tmp_path):
    model = POAR(ENV, POARConfig(**SMALL_POAR)).learn(SMALL["n_envs"] * SMALL["n_steps"])
    path = model.save(tmp_path / "model.pt")
    loaded = POAR.load(path)
    obs = np.random.default_rng(0).integers(0, 255, (5, 36, 36, 3), dtype=np.uint8)
    np.testing.assert_array_equal(model.predict(obs)[0], loaded.predict(obs)[0])
    assert isinstance(loaded.predict(obs[0])[0], int)
    with pytest.raises(ValueError, match="poar"):
        PPO.load(path)  # the wrong class
    (tmp_path / "junk.pt").write_bytes(b"\x00" * 100)
    with pytest.raises(ValueError, match="readable"):
        POAR.load(tmp_path / "junk.pt")
    with pytest.raises(FileNotFoundError):
        POAR.load(tmp_path / "missing.pt")
    with pytest.raises(ValueError, match="obs must have shape"):
        model.predict(np.zeros((36, 36)))


@pytest.mark.parametrize("method", list(METHODS))
def test_every_method_runs(method):
    overrides = dict(SMALL_POAR if method.startswith(("poar", "decoupled")) else SMALL)
    overrides.pop("srl_window", None) if method.startswith("decoupled") else None
    if method.endswith("combined"):
        overrides.pop("layout")
    if method.startswith("decoupled"):
        overrides.update(pretrain_episodes=1, pretrain_steps=3, pretrain_batch_size=32)
    if method == "ppo-gt":
        overrides["env_kwargs"] = {}
    model = make_model(method, ENV, **overrides).learn(2 * 32)
    assert model.update == 2 and len(model.history) == 2
    returns = model.evaluate(1)
    assert returns.shape == (1,) and np.isfinite(returns).all()
    if isinstance(model, Decoupled):
        assert model.pretrained and len(model.pretrain_history["total"]) == 3


def test_config_errors_name_the_field():
    with pytest.raises(ValueError, match="n_minibatches"):
        PPOConfig(n_envs=3, n_steps=5, n_minibatches=4)
    with pytest.raises(ValueError, match="gamma"):
        PPOConfig(gamma=1.5)
    with pytest.raises(ValueError, match="alpha"):
        POARConfig(alpha=-1)
    with pytest.raises(ValueError, match="srl_window"):
        POARConfig(srl_window=7)
    with pytest.raises(ValueError, match="demos"):
        POARConfig(layout="autoencoder:1:8 domain:1:2")
    with pytest.raises(ValueError, match="method"):
        method_config("sac")
    with pytest.raises(ValueError, match="vector_net"):
        PPOConfig(vector_net="tied")
    with pytest.raises(ValueError, match="precision"):
        PPOConfig(precision="float16")


def test_vector_observations_get_separate_policy_and_value_networks():
    """From vectors pi and V share no weight (SB3's MlpPolicy); "shared" keeps the pixel network's single trunk."""
    config = dict(SMALL, env_kwargs={"obs_mode": "state"})
    agent = PPO(ENV, PPOConfig(**config)).agent
    policy, value = set(agent.policy_head.parameters()), set(agent.value_head.parameters())
    assert not policy & value and not list(agent.encoder.parameters())
    assert sum(isinstance(m, torch.nn.Tanh) for m in agent.policy_head.modules()) == 2
    obs = np.array([1.0, 2.0, 3.0, 3.0])  # float64, as a user may pass it
    logits, v, state = agent(torch.as_tensor(obs)[None])
    assert logits.shape == (1, 4) and v.shape == (1,) and torch.equal(state, torch.tensor([[1.0, 2.0, 3.0, 3.0]]))
    # the value loss moves no policy weight
    v.sum().backward()
    assert all(p.grad is None for p in agent.policy_head.parameters())
    shared = PPO(ENV, PPOConfig(**config, vector_net="shared", state_dim=16)).agent
    assert len(list(shared.encoder.parameters())) > 0 and shared(torch.as_tensor(obs)[None])[2].shape == (1, 16)


def test_a_checkpoint_from_before_vector_net_loads_with_the_shared_trunk(tmp_path):
    config = PPOConfig(**dict(SMALL, env_kwargs={"obs_mode": "state"}), vector_net="shared", state_dim=16)
    path = PPO(ENV, config).learn(32).save(tmp_path / "old.pt")
    ckpt = torch.load(path, weights_only=True)
    del ckpt["config"]["vector_net"]  # what a checkpoint written before the field existed holds
    torch.save(ckpt, path)
    model = PPO.load(path)
    assert model.config.vector_net == "shared" and model.update == 1


def test_bfloat16_runs_the_pixel_networks_in_bfloat16_and_keeps_float32_weights():
    """precision="bfloat16": encoder and decoder compute under autocast, everything stored stays float32, the
    states differ from float32's but by less than 3% (bfloat16 keeps ~3 significant digits; measured ~0.6%), and a
    POAR update trains (weights move, losses finite)."""
    model = POAR(ENV, POARConfig(**SMALL_POAR, precision="bfloat16"))
    assert model.srl.encoder.precision == "bfloat16" and model.srl.decoder.precision == "bfloat16"
    obs = model._next_obs
    with torch.no_grad():
        state_bf16 = model.srl.encoder(obs)
        model.srl.encoder.precision = "float32"
        state_fp32 = model.srl.encoder(obs)
        model.srl.encoder.precision = "bfloat16"
    assert state_bf16.dtype == torch.float32
    assert 0 < (state_bf16 - state_fp32).norm() / state_fp32.norm() < 0.03
    before = copy.deepcopy(model.srl.state_dict())
    model.learn(32)
    assert all(np.isfinite(v) for k, v in model.history[-1].items() if k.startswith(("losses/", "srl/")))
    after = model.srl.state_dict()
    assert all(t.dtype == torch.float32 for t in after.values())
    assert any(not torch.equal(before[k], after[k]) for k in before)
    assert all(s["exp_avg"].dtype == torch.float32 for s in model.optimizers["srl"].state.values())


def test_the_speed_benchmark_trains_one_iteration_per_call_and_takes_turns():
    """bench_rl times one iteration per call (a learn() whose callback stops it, then continues the same run), and
    times every learner once per round after one warm-up iteration, in an order that rotates from round to round."""
    from poar_lite import bench_rl

    model = PPO(ENV, PPOConfig(**SMALL))
    steps, train = bench_rl._ours(lambda env_id, config: model, model.config, ENV)
    train()
    train()
    assert steps == 32 and model.update == 2 and model.global_step == 64 and len(model.history) == 2

    calls = []
    fake = {key: (key, 100, lambda key=key: calls.append(key)) for key in "abc"}
    rounds = bench_rl.time_rounds(fake, 3)
    assert calls == list("abc") + list("abc") + list("bca") + list("cab")
    assert len(rounds) == 3 and all(set(r) == set("abc") and min(r.values()) > 0 for r in rounds)
