"""The loop machinery every learner shares (``common/learner.py``): resuming, interruptions, non-finite losses,
checkpoint files, the one-``log_iteration``-per-iteration rule. Small settings, seconds each."""
import numpy as np
import pytest
import torch

from poar_lite import POAR, PPO, NonFiniteLossError, POARConfig, PPOConfig, read_checkpoint

LEARNERS = {"ppo": (PPO, PPOConfig, "small"), "poar": (POAR, POARConfig, "small_poar")}


@pytest.fixture(params=list(LEARNERS))
def learner(request):
    """(learner class, its test-sized config)."""
    cls, config_class, settings = LEARNERS[request.param]
    return cls, config_class(**request.getfixturevalue(settings))


def assert_same_training(a, b):
    """Two models that trained the same updates hold the same numbers: logged losses and returns, weights."""
    assert [r["global_step"] for r in a.history] == [r["global_step"] for r in b.history]
    for row_a, row_b in zip(a.history, b.history):
        for key in row_a:
            if key.startswith(("losses/", "srl/", "charts/episod", "charts/learning_rate")):
                np.testing.assert_equal(row_a[key], row_b[key], err_msg=key)
    for p, q in zip(a.agent.parameters(), b.agent.parameters()):
        assert torch.equal(p, q)
    for name in a.optimizers:
        for s, t in zip(a.optimizers[name].state.values(), b.optimizers[name].state.values()):
            assert torch.equal(s["exp_avg"], t["exp_avg"])


def test_resume_equals_uninterrupted(env_id, learner, tmp_path):
    cls, config = learner
    total = 4 * config.batch_size
    straight = cls(env_id, config).learn(total)
    stopped = cls(env_id, config, run_dir=tmp_path).learn(total, callback=lambda m: m.update < 2)
    assert stopped.update == 2
    # pretend the first session trained for 1000 s: the resumed clock must go on from there, not restart at 0
    ckpt = read_checkpoint(tmp_path / "checkpoint.pt")
    ckpt["history"] = [{**row, "time_s": row["time_s"] + 1000.0} for row in ckpt["history"]]
    torch.save(ckpt, tmp_path / "checkpoint.pt")
    resumed = cls.load(tmp_path / "checkpoint.pt")
    assert resumed.update == 2 and resumed.global_step == 2 * config.batch_size
    resumed.learn(total)
    assert all(row["time_s"] > 1000.0 for row in resumed.history[2:]), "time_s restarted at the resume"
    assert_same_training(straight, resumed)
    with pytest.raises(ValueError, match="same total_timesteps"):
        resumed.learn(2 * total)


def test_a_callback_returning_false_stops_and_the_next_learn_continues(env_id, small):
    model = PPO(env_id, PPOConfig(**small))
    seen = []
    model.learn(10 ** 6, callback=lambda m: seen.append(m.update) or False)
    assert seen == [1] and model.update == 1 and len(model.history) == 1
    model.learn(10 ** 6, callback=lambda m: False)
    assert model.update == 2 and model.global_step == 2 * model.config.batch_size
    assert [row["update"] for row in model.history] == [1, 2]


def test_a_ctrl_c_in_a_callback_leaves_a_checkpoint_of_the_last_complete_iteration(env_id, small, tmp_path):
    model = PPO(env_id, PPOConfig(**small), run_dir=tmp_path)

    def interrupt(m):
        if m.update == 3:
            raise KeyboardInterrupt

    total = 6 * model.config.batch_size
    with pytest.raises(KeyboardInterrupt):
        model.learn(total, callback=interrupt)
    resumed = PPO.load(tmp_path)  # a run folder works as well as the file
    assert resumed.update == 3 and (tmp_path / "metrics.csv").is_file()
    assert len((tmp_path / "metrics.csv").read_text().splitlines()) == 1 + 3
    resumed.learn(total)
    assert resumed.update == 6
    assert_same_training(PPO(env_id, PPOConfig(**small)).learn(total), resumed)


class FailsInItsThirdUpdate(PPO):
    """PPO whose third ``optimize`` raises halfway through its iteration: after the rollout moved the envs and the
    RNG on, after some of its minibatch steps changed the weights. No callback involved."""

    calls = 0

    def optimize(self, rollout, advantages, returns, update, n_updates):
        self.calls += 1
        if self.calls == 3:
            super().optimize(rollout, advantages, returns, update, n_updates)  # the weights move
            raise RuntimeError("a crash inside the iteration")
        return super().optimize(rollout, advantages, returns, update, n_updates)


def test_an_error_inside_an_iteration_leaves_the_state_from_before_it(env_id, small, tmp_path):
    total = 6 * 32
    model = FailsInItsThirdUpdate(env_id, PPOConfig(**small), run_dir=tmp_path)
    with pytest.raises(RuntimeError, match="a crash inside"):
        model.learn(total)
    assert model.update == 2  # the failed iteration never logged
    resumed = PPO.load(tmp_path / "checkpoint.pt")
    assert resumed.update == 2 and len(resumed.history) == 2
    resumed.learn(total)
    # the checkpoint holds the state before the failed iteration began: the resumed run is the uninterrupted one
    assert_same_training(PPO(env_id, PPOConfig(**small)).learn(total), resumed)


class PoisonedLoss(PPO):
    """PPO whose loss turns NaN from the third update on."""

    def loss(self, logits, value, batch, index):
        loss, metrics = super().loss(logits, value, batch, index)
        return (loss * float("nan") if self.update >= 2 else loss), metrics


class PoisonedPOAR(POAR):
    def loss(self, logits, value, batch, index):
        loss, metrics = super().loss(logits, value, batch, index)
        return (loss * float("inf") if self.update >= 2 else loss), metrics


@pytest.mark.parametrize("cls,loader,settings", [(PoisonedLoss, PPO, "small"), (PoisonedPOAR, POAR, "small_poar")])
def test_non_finite_loss_stops_with_the_last_good_checkpoint(env_id, cls, loader, settings, request, tmp_path):
    config = loader.config_class(**request.getfixturevalue(settings))
    model = cls(env_id, config, run_dir=tmp_path)
    with pytest.raises(NonFiniteLossError, match="PPO loss became (nan|-?inf) at update 3"):
        model.learn(5 * config.batch_size)
    kept = loader.load(tmp_path / "checkpoint.pt")
    assert kept.update == 2
    assert all(torch.isfinite(p).all() for p in kept.agent.parameters())
    assert isinstance(NonFiniteLossError("x"), FloatingPointError)


def test_a_non_finite_srl_loss_stops_poar_too(env_id, small_poar, tmp_path):
    """A prior weight of 1e39 is a finite number, but the weighted float32 loss overflows to inf."""
    config = POARConfig(**{**small_poar, "layout": "autoencoder:1:8 reward:1:-1 inverse:1e39:4 forward:1:4"})
    model = POAR(env_id, config, run_dir=tmp_path)
    initial = [p.detach().clone() for p in model.srl.parameters()]
    with pytest.raises(NonFiniteLossError, match="SRL loss became inf at update 1"):
        model.learn(3 * config.batch_size)
    kept = POAR.load(tmp_path)  # the state before the failed update: the model as built
    assert kept.update == 0 and kept.history == []
    assert all(torch.equal(p, q) for p, q in zip(initial, kept.srl.parameters()))


def test_checkpoint_every_writes_during_training(env_id, small, tmp_path):
    seen = []

    def look(m):
        path = tmp_path / "checkpoint.pt"
        seen.append(read_checkpoint(path)["progress"]["update"] if path.exists() else None)

    PPO(env_id, PPOConfig(**{**small, "checkpoint_every": 2}), run_dir=tmp_path).learn(5 * 32, callback=look)
    assert seen == [None, 2, 2, 4, 4]
    assert read_checkpoint(tmp_path / "checkpoint.pt")["progress"]["update"] == 5  # and at the end


class NeverLogs(PPO):
    def learn(self, total_timesteps, callback=None, progress_bar=False):
        for update, n_updates in self.iterations(total_timesteps, callback, progress_bar):
            self.iteration(update, n_updates)
        return self


class LogsTwice(PPO):
    def learn(self, total_timesteps, callback=None, progress_bar=False):
        for update, n_updates in self.iterations(total_timesteps, callback, progress_bar):
            metrics = self.iteration(update, n_updates)
            self.log_iteration(metrics)
            self.log_iteration(metrics)
        return self


@pytest.mark.parametrize("cls", [NeverLogs, LogsTwice])
def test_each_iteration_must_call_log_iteration_once(env_id, small, cls):
    with pytest.raises(RuntimeError, match=r"must call log_iteration\(metrics\) once"):
        cls(env_id, PPOConfig(**small)).learn(3 * 32)


def test_a_custom_loop_on_iterations_gets_the_machinery(env_id, small, tmp_path):
    """A subclass's own loop: ``iterations`` yields (n, N), ``log_iteration`` adds the row, the end checkpoints."""

    class Counting(PPO):
        def learn(self, total_timesteps, callback=None, progress_bar=False):
            for update, n_updates in self.iterations(total_timesteps, callback, progress_bar):
                self.log_iteration({"custom/update": update, "custom/of": n_updates})
            return self

    model = Counting(env_id, PPOConfig(**small), run_dir=tmp_path).learn(3 * 32 - 5, progress_bar=True)
    assert [(r["custom/update"], r["custom/of"]) for r in model.history] == [(1, 3), (2, 3), (3, 3)]
    assert [r["global_step"] for r in model.history] == [32, 64, 96]
    assert read_checkpoint(tmp_path / "checkpoint.pt")["progress"] == {"global_step": 96, "update": 3,
                                                                       "total_updates": 3}
    with pytest.raises(ValueError, match="total_timesteps"):
        model.learn(0)


def test_save_load_round_trip_and_bad_files(env_id, small_poar, tmp_path):
    model = POAR(env_id, POARConfig(**small_poar)).learn(32)
    path = model.save(tmp_path / "model.pt")
    loaded = POAR.load(path)
    assert loaded.update == 1 and loaded.config == model.config
    np.testing.assert_equal(loaded.history, model.history)  # NaN returns included
    for p, q in zip(model.srl.parameters(), loaded.srl.parameters()):
        assert torch.equal(p, q)
    obs = np.random.default_rng(0).integers(0, 255, (5, 36, 36, 3), dtype=np.uint8)
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    assert isinstance(loaded.predict(obs[0])[0], int)
    with pytest.raises(ValueError, match="poar"):
        PPO.load(path)  # the wrong class
    (tmp_path / "junk.pt").write_bytes(b"\x00" * 100)
    with pytest.raises(ValueError, match="readable"):
        POAR.load(tmp_path / "junk.pt")
    torch.save({"format": "something-else"}, tmp_path / "other.pt")
    with pytest.raises(ValueError, match="format='something-else'"):
        POAR.load(tmp_path / "other.pt")
    torch.save({"a": object()}, tmp_path / "pickled.pt")  # objects that only a pickle could rebuild
    with pytest.raises(ValueError, match="readable"):
        read_checkpoint(tmp_path / "pickled.pt")
    with pytest.raises(FileNotFoundError):
        POAR.load(tmp_path / "missing.pt")
    with pytest.raises(ValueError, match="obs must have shape"):
        model.predict(np.zeros((36, 36)))


def test_learn_again_after_an_interruption_goes_on_from_the_last_complete_update(env_id, small, tmp_path):
    """Ctrl-C inside an update: the model itself is put back to the last complete update, so calling learn again
    in the same session gives the numbers of a run that was never stopped."""
    import torch as _torch

    from poar_lite import PPO, PPOConfig

    class InterruptedOnce(PPO):
        calls = 0

        def collect_rollout(self):
            InterruptedOnce.calls += 1
            if InterruptedOnce.calls == 2:  # half-way into update 2: the envs have stepped, nothing is logged
                self.envs.step(np.zeros(self.config.n_envs, dtype=np.int64))
                raise KeyboardInterrupt
            return super().collect_rollout()

    steps = 3 * small["n_envs"] * small["n_steps"]
    straight = PPO(env_id, PPOConfig(**small)).learn(steps)
    model = InterruptedOnce(env_id, PPOConfig(**small), run_dir=tmp_path)
    with pytest.raises(KeyboardInterrupt):
        model.learn(steps)
    assert model.update == 1
    model.learn(steps)
    for p, q in zip(straight.agent.parameters(), model.agent.parameters()):
        assert _torch.equal(p, q)
    without_folder = InterruptedOnce(env_id, PPOConfig(**small))
    InterruptedOnce.calls = 0
    with pytest.raises(KeyboardInterrupt):
        without_folder.learn(steps)
    with pytest.raises(RuntimeError, match="interrupted half-way"):
        without_folder.learn(steps)


def test_a_run_stopped_by_its_callback_ends_its_progress_bar_where_it_stopped(env_id, small, capsys):
    """Not frozen part-way with an ETA: the bar's total becomes the steps run, and it says why it ended."""
    PPO(env_id, PPOConfig(**small)).learn(5 * 32, callback=lambda m: m.update < 2, progress_bar=True)
    last = capsys.readouterr().err.replace("\r", "\n").strip().splitlines()[-1]
    assert "(stopped by the callback)" in last and "100%" in last and "64/64" in last
