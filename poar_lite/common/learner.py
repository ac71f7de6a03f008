"""What every learner here (PPO, POAR, the decoupled baseline) shares: construction, the training loop's machinery,
and the Stable-Baselines3-shaped API around it.

* ``Model(env_id, config, run_dir=...)``; ``.learn(total_timesteps, callback=..., progress_bar=True)`` returns self;
* ``.predict(obs, state=None, episode_start=None, deterministic=False)`` -> ``(action, None)``, as SB3's (so
  ``stable_baselines3.common.evaluation.evaluate_policy`` accepts our models); ``.evaluate(n_episodes)`` -> returns;
* ``.save(path)`` / ``Model.load(path)``: one file with the networks, every optimizer, the schedules' progress, the
  RNG states and the environments' states, read back without running pickles (``checkpoints.py``).

A subclass provides ``build()`` (sets ``agent``, ``optimizers`` and ``modules``) and runs its iterations inside
``for update, n_updates in self.iterations(...)``, reporting each with ``log_iteration(metrics)``.
"""
from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path
from typing import Callable

import gymnasium as gym
import numpy as np
import torch

from ..encoder import is_pixel_space
from . import checkpoints
from .checks import check_positive_int
from .logs import RunLog
from .vector_env import env_kwargs_of, episode_statistics, make_vec_env


class NonFiniteLossError(FloatingPointError):
    """A loss became NaN or infinite; the last good checkpoint is kept in the run folder."""


def set_learning_rate(optimizer: torch.optim.Optimizer, lr: float) -> None:
    for group in optimizer.param_groups:
        group["lr"] = lr


def resolve_device(device: str) -> torch.device:
    """``"auto"``: CUDA if there is a GPU, else Apple's MPS, else the CPU; otherwise the device named, if present."""
    if device == "auto":
        if torch.cuda.is_available():
            return torch.device("cuda")
        if getattr(torch.backends, "mps", None) is not None and torch.backends.mps.is_available():
            return torch.device("mps")
        return torch.device("cpu")
    wanted = torch.device(device)
    if wanted.type == "cuda" and not torch.cuda.is_available():
        raise ValueError(f"device={device!r}, but torch sees no CUDA GPU here; use 'auto' or 'cpu'")
    if wanted.type == "mps" and not (getattr(torch.backends, "mps", None) and torch.backends.mps.is_available()):
        raise ValueError(f"device={device!r}, but Apple's MPS is not available here; use 'auto' or 'cpu'")
    return wanted


class Learner:
    algorithm = "learner"
    config_class: type = None

    def __init__(self, env, config=None, run_dir: str | Path | None = None, **overrides):
        if config is None:
            config = self.config_class(**overrides)
        elif overrides:
            config = dataclasses.replace(config, **overrides)
        if not isinstance(config, self.config_class):
            raise TypeError(f"config must be a {self.config_class.__name__}, got {type(config).__name__}")
        self.config = config
        self.envs = make_vec_env(env, config.n_envs, config.env_kwargs)
        if self.envs.num_envs != config.n_envs:
            raise ValueError(f"config.n_envs={config.n_envs} but the given vector env has {self.envs.num_envs}")
        self.env_id = env if isinstance(env, str) else getattr(self.envs.spec, "id", None)
        #: what ``evaluate`` and ``load`` make the env with: the config's arguments, or a given vector env's own
        self.env_kwargs = dict(config.env_kwargs) if isinstance(env, str) else env_kwargs_of(self.envs)
        self.pixels = is_pixel_space(self.envs.single_observation_space)
        self.run_dir = Path(run_dir) if run_dir is not None else None
        self.run_log = RunLog(self.run_dir) if self.run_dir is not None else None  # metrics.csv, TensorBoard
        torch.manual_seed(config.seed)
        self.generator = torch.Generator().manual_seed(config.seed)  # minibatch order, SRL batches
        self.device = resolve_device(config.device)
        self.build()
        for module in self.modules.values():  # in place: the optimizers built with them keep their parameters
            module.to(self.device)
        obs, _ = self.envs.reset(seed=config.seed)
        self.next_obs = torch.as_tensor(obs)
        self.global_step, self.update, self.total_updates = 0, 0, None
        self.history: list[dict] = []
        #: Gymnasium's RecordEpisodeStatistics over the envs: each env's running return and length, the recent returns
        self.episode_stats = episode_statistics(self.envs)
        self.finished_episodes: list[tuple[float, int]] = []  # (return, length) since the last log row
        self.last_rollout = None
        self.resumed = False  # loaded from a checkpoint: learn(total) continues towards its total, if any is left
        self.stale = None  # why this model cannot train on, after an update was interrupted half-way
        self.start_time = time.perf_counter()

    def build(self) -> None:
        """Set ``self.agent`` (obs -> logits, value, state), ``self.optimizers`` and ``self.modules`` (saved)."""
        raise NotImplementedError

    def check_finite(self, loss: torch.Tensor, name: str) -> None:
        if not torch.isfinite(loss):
            raise NonFiniteLossError(f"{name} became {loss.item()} at update {self.update + 1} "
                                     f"(step {self.global_step}); training stopped")

    # -- the loop's machinery ---------------------------------------------------------------------------------------
    def iterations(self, total_timesteps: int, callback: Callable | None = None, progress_bar: bool = False):
        """Yield ``(n, N)`` for each update still to do towards ``total_timesteps``; the caller trains update n and
        reports it with ``log_iteration``. Around each: the progress bar, periodic checkpoints, the callback. If the
        caller's loop body raises (Ctrl-C, a crash, a non-finite loss), CPython closes this generator as the error
        leaves the loop (``learn`` keeps no other reference to it): it writes a checkpoint of the last complete
        iteration to the run folder and puts the model back to that state, so a later ``learn`` goes on from there.
        """
        if self.stale:
            raise RuntimeError(self.stale)
        check_positive_int("total_timesteps", total_timesteps)
        n_updates = math.ceil(total_timesteps / self.config.batch_size)
        if self.total_updates is not None and self.update > 0 and n_updates != self.total_updates:
            raise ValueError(f"this model was trained towards {self.total_updates * self.config.batch_size} steps; "
                             f"resume with the same total_timesteps (the schedules depend on it)")
        if self.total_updates is not None and self.update >= n_updates and not self.resumed:
            raise ValueError(
                f"this model has already trained its {self.global_step} steps: learn(total_timesteps) trains up to "
                f"total_timesteps, and the learning rates decay to zero at that total, so there is nothing left to "
                f"continue. Train a new model with the larger total (or load its checkpoint to resume a run that was "
                f"cut off)")
        self.total_updates, self.resumed = n_updates, False
        bar = None
        if progress_bar:
            from tqdm import tqdm  # text, not a widget: it shows in every front end and in the book
            bar = tqdm(total=n_updates * self.config.batch_size, initial=self.global_step, unit="step",
                       desc=f"{self.algorithm} {self.env_id}")
        written = None  # the update whose checkpoint was written last
        try:
            while self.update < n_updates:
                # the last consistent state, to be written and restored if this iteration fails; without a run
                # folder it is not taken (a copy of every weight and Adam moment), and a failure leaves the model
                # unusable instead
                snapshot = self.snapshot() if self.run_dir is not None else None
                done_before = self.update
                try:
                    yield self.update + 1, n_updates
                except GeneratorExit:
                    if self.update > done_before:  # the iteration had completed: its state is consistent
                        if self.run_dir is not None:
                            self.write_checkpoint(self.snapshot())
                    elif snapshot is not None:
                        self.write_checkpoint(snapshot)
                        checkpoints.restore(self, snapshot)
                    else:
                        self.stale = (f"update {done_before + 1} was interrupted half-way, so this model's networks, "
                                      f"optimizers and environments disagree; build it again, or give it a run_dir "
                                      f"to have the last complete update checkpointed and restored")
                    raise
                if self.update != done_before + 1:
                    raise RuntimeError("each iteration of the training loop must call log_iteration(metrics) once")
                if bar is not None:
                    bar.update(self.config.batch_size)
                    if self.episode_stats.return_queue:
                        bar.set_postfix(ret=f"{np.mean(self.episode_stats.return_queue):.1f}")
                every = self.config.checkpoint_every
                if self.run_dir is not None and every and self.update % every == 0:
                    self.write_checkpoint(self.snapshot())
                    written = self.update
                try:
                    stop = callback is not None and callback(self) is False
                except BaseException:  # the iteration itself completed: keep it
                    if self.run_dir is not None:
                        self.write_checkpoint(self.snapshot())
                    raise
                if stop:
                    if bar is not None:  # the bar ends where the run did, not frozen part-way with an ETA
                        bar.total = bar.n
                        bar.set_description(f"{self.algorithm} {self.env_id} (stopped by the callback)")
                    break
        finally:
            if bar is not None:
                bar.close()
        if self.run_dir is not None and written != self.update:
            self.write_checkpoint(self.snapshot())

    def log_iteration(self, metrics: dict) -> None:
        """Count one iteration as done and add its row to ``history`` (and so to metrics.csv)."""
        self.update += 1
        self.global_step += self.config.batch_size
        finished, self.finished_episodes = self.finished_episodes, []
        row = {"global_step": self.global_step, "update": self.update, "time_s": self.elapsed_s(),
               "charts/episodic_return": float(np.mean([r for r, _ in finished])) if finished else float("nan"),
               "charts/episodes": len(finished)}
        row.update(metrics)
        total = metrics.get("time/rollout_s", 0) + metrics.get("time/update_s", 0)
        row["charts/sps"] = self.config.batch_size / total if total > 0 else float("nan")
        self.history.append(row)
        if self.run_log is not None:
            self.run_log.append(row, [length for _, length in finished])

    def elapsed_s(self) -> float:
        """Seconds of wall time since the model was built, or since it was loaded plus the time its checkpoint had
        recorded (the time lost between that checkpoint and the interruption is not counted)."""
        return time.perf_counter() - self.start_time

    # -- using a trained model --------------------------------------------------------------------------------------
    @torch.no_grad()
    def predict(self, observation, state=None, episode_start=None, deterministic: bool = False):
        """Action(s) for one observation ``obs_shape`` or a batch ``(B, *obs_shape)``: the most likely one
        (``deterministic``) or one drawn from pi. Returns ``(action, None)``: these policies keep no recurrent
        ``state``, so ``state`` and ``episode_start`` (Stable-Baselines3's arguments) change nothing."""
        obs_shape = self.envs.single_observation_space.shape
        batch = torch.as_tensor(np.asarray(observation))
        single = tuple(batch.shape) == tuple(obs_shape)
        if single:
            batch = batch[None]
        if tuple(batch.shape[1:]) != tuple(obs_shape):
            raise ValueError(f"obs must have shape {obs_shape} or (B, *{obs_shape}), got {tuple(batch.shape)}")
        logits = self.agent(batch.to(self.device))[0]
        action = logits.argmax(-1) if deterministic else torch.distributions.Categorical(logits=logits).sample()
        action = action.cpu().numpy()
        return (int(action[0]) if single else action), None

    def evaluate(self, n_episodes: int = 10, deterministic: bool = True, seed: int = 1_000_000) -> np.ndarray:
        """Returns of ``n_episodes`` full episodes on a fresh env (resets seeded ``seed + i``), ``(n_episodes,)``."""
        from ..envs.experts import run_episodes

        if self.env_id is None:
            raise ValueError("evaluate needs an env id; this model was built from an unnamed vector env")
        env = gym.make(self.env_id, **self.env_kwargs)
        try:
            return run_episodes(env, self, n_episodes, seed, deterministic=deterministic)
        finally:
            env.close()

    # -- checkpoints ------------------------------------------------------------------------------------------------
    def extra_state(self) -> dict:
        """A subclass's own state for checkpoints, plain values only."""
        return {}

    def load_extra_state(self, state: dict) -> None:
        pass

    def snapshot(self) -> dict:
        """Everything needed to continue exactly from here, as tensors and plain values."""
        return checkpoints.snapshot(self)

    def write_checkpoint(self, snapshot: dict) -> None:
        if self.run_dir is not None:
            checkpoints.write(self.run_dir, snapshot)
            self.run_log.flush()

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        torch.save(self.snapshot(), path)
        return path

    @classmethod
    def load(cls, path: str | Path, env=None, run_dir: str | Path | None = None, device: str | None = None):
        """Rebuild a model from ``save``'s file (or a run folder holding ``checkpoint.pt``) and restore its state;
        ``device`` puts it elsewhere than where it trained (a GPU run on a laptop, say)."""
        path = checkpoints.checkpoint_path(path)
        return cls.from_checkpoint(checkpoints.read(path), path, env, run_dir, device)

    @classmethod
    def from_checkpoint(cls, ckpt: dict, path: Path, env=None, run_dir=None, device: str | None = None):
        if ckpt["algorithm"] != cls.algorithm:
            raise ValueError(f"{path} holds a {ckpt['algorithm']!r} model; load it with that class, not {cls.__name__}")
        config = cls.config_class(**{**ckpt["config"], **({} if device is None else {"device": device})})
        if env is None:  # the env it trained on: its id, with the arguments it was made with
            env = make_vec_env(ckpt["env_id"], config.n_envs, ckpt.get("env_kwargs", config.env_kwargs))
        model = cls(env, config, run_dir=run_dir or path.parent)
        checkpoints.restore(model, ckpt)
        model.resumed = True
        return model
