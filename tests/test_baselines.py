"""Table 1's SB3 baselines (A2C, PPO-LSTM) in the run folders: rows, summary, checkpoints without pickles, resume."""
import csv
import json
import sys

import numpy as np
import pytest
import torch

pytest.importorskip("stable_baselines3")
pytest.importorskip("sb3_contrib")

from poar_lite.common.checkpoints import read  # noqa: E402
from poar_lite.experiments import baselines  # noqa: E402
from poar_lite.experiments.baselines import A2CBaseline, LSTMBaseline  # noqa: E402
from poar_lite.experiments.runs import train  # noqa: E402

ENV = "poar_lite/MobileRobot-v0"
TINY = dict(n_envs=2, state_dim=16, env_kwargs={"image_size": 36, "random_target": False})


def rows(run_dir):
    with open(run_dir / "metrics.csv", newline="") as handle:
        return list(csv.DictReader(handle))


def test_a2c_trains_into_a_run_folder_and_resumes(tmp_path):
    summary = train(ENV, "a2c-pixels", 1024, seed=0, run_dir=tmp_path, progress_bar=False, eval_episodes=1, **TINY)
    assert summary["steps"] == 1024 and np.isfinite(summary["eval_return_mean"])
    assert len(rows(tmp_path)) == 1 and int(rows(tmp_path)[0]["global_step"]) >= 1024
    ckpt = read(tmp_path / "checkpoint.pt")  # weights_only: no pickles run
    assert ckpt["algorithm"] == "a2c" and ckpt["num_timesteps"] >= 1024
    model = A2CBaseline.load(tmp_path)
    assert model.global_step == ckpt["num_timesteps"] and len(model.history) == 1
    for name, value in model.model.policy.state_dict().items():
        np.testing.assert_array_equal(value.numpy(), ckpt["policy"][name].numpy(), err_msg=name)
    model.learn(2048, progress_bar=False)  # goes on from its step count: one more row, not two
    assert model.global_step >= 2048 and [int(r["update"]) for r in rows(tmp_path)] == [1, 2]
    assert json.loads((tmp_path / "config.json").read_text())["algorithm"] == "a2c"


def test_a_finished_run_is_not_trained_again(tmp_path, capsys):
    train(ENV, "a2c-pixels", 1024, seed=0, run_dir=tmp_path, progress_bar=False, eval_episodes=1, **TINY)
    train(ENV, "a2c-pixels", 1024, seed=0, run_dir=tmp_path, progress_bar=False, eval_episodes=1, **TINY)
    assert "already finished" in capsys.readouterr().out


def test_ppo_lstm_keeps_its_memory_through_an_episode(tmp_path):
    model = LSTMBaseline(ENV, run_dir=tmp_path, n_steps=16, n_minibatches=2, n_epochs=1, lstm_hidden=8, **TINY)
    model.learn(64, progress_bar=False)
    obs = np.zeros((36, 36, 3), np.uint8)
    _, state = model.predict(obs, episode_start=np.array([True]))
    assert state is not None and state[0].shape[-1] == 8  # the LSTM's (h, c), to hand back next step
    assert model.evaluate(1).shape == (1,)
    assert read(tmp_path / "checkpoint.pt")["algorithm"] == "ppo-lstm"
    with pytest.raises(ValueError, match="ppo-lstm"):
        A2CBaseline.load(tmp_path)


def test_evaluate_says_it_reads_the_course_learners_only(tmp_path):
    from poar_lite.experiments.evaluation import load_run

    train(ENV, "a2c-pixels", 1024, seed=0, run_dir=tmp_path, progress_bar=False, eval_episodes=1, **TINY)
    with pytest.raises(ValueError, match="summary.json"):
        load_run(tmp_path)


def test_a_missing_package_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "sb3_contrib", None)
    with pytest.raises(ImportError, match=r"sb3-contrib.*\.\[bench\]"):
        LSTMBaseline(ENV, **TINY)


@pytest.mark.parametrize("shared_lstm", [False, True])
def test_the_value_loss_trains_ppo_lstms_cnn_unless_the_lstm_is_shared(shared_lstm):
    """sb3-contrib detaches the value head from a shared LSTM; with one LSTM per head (our default) the value's
    gradient reaches the CNN, as in our PPO."""
    model = LSTMBaseline(ENV, n_steps=16, n_minibatches=2, lstm_hidden=8, shared_lstm=shared_lstm, **TINY)
    policy = model.model.policy
    obs = torch.as_tensor(model.model.get_env().reset(), dtype=torch.float32)  # (2, 3, 36, 36): SB3's channels first
    hidden = torch.zeros(1, len(obs), 8)
    policy.predict_values(obs, (hidden, hidden), torch.ones(len(obs))).sum().backward()
    cnn = [p.grad for p in policy.features_extractor.parameters()]
    reached = any(g is not None and bool(g.abs().sum() > 0) for g in cnn)
    assert reached == (not shared_lstm)
