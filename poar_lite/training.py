"""What every learner here shares: the training loop and the tools around it.

``Trainer`` gives PPO, POAR and the decoupled baseline a Stable-Baselines3-shaped API:

* ``Model(env_id, config, run_dir=...)``; ``.learn(total_timesteps, callback=..., progress_bar=True)`` returns self;
* ``.predict(obs, deterministic=True)`` -> ``(action, None)``; ``.evaluate(n_episodes)`` -> episode returns;
* ``.save(path)`` / ``Model.load(path)``: one file with the networks, every optimizer, the schedules' progress, the
  RNG states and the environments' states, read back with ``torch.load(weights_only=True)`` (no pickles run).

Safety: the state at the start of each iteration is kept in memory, so a Ctrl-C, a crash or a non-finite loss writes
a checkpoint of the last complete iteration to the run folder before the error propagates. Resuming from it
(``Model.load(run_dir / "checkpoint.pt").learn(same total)``) gives the same numbers as a run that was never
stopped, on the same machine, for the poar_lite environments (they can save their exact state); for other
Gymnasium envs the environments restart from fresh episodes.

Subclasses provide ``_build`` (networks, ``self.optimizers``) and ``_iteration(update, n_updates) -> metrics``.
"""
from __future__ import annotations

import copy
import csv
import dataclasses
import math
import time
from collections import deque
from pathlib import Path
from typing import Callable

import gymnasium as gym
import numpy as np
import torch

from .encoder import is_pixel_space, use_precision

CHECKPOINT_FORMAT = "poar_lite-checkpoint-v1"


class NonFiniteLossError(FloatingPointError):
    """A loss became NaN or infinite; the last good checkpoint is kept in the run folder."""


def _time_limit(env: gym.Env):
    while env is not None:
        if isinstance(env, gym.wrappers.TimeLimit):
            return env
        env = getattr(env, "env", None)
    return None


def _to_plain(value):
    """Config values -> types that ``torch.load(weights_only=True)`` accepts (tuples become lists)."""
    if isinstance(value, dict):
        return {str(k): _to_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_to_plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


class Trainer:
    algorithm = "trainer"
    config_class: type = None

    def __init__(self, env, config=None, run_dir: str | Path | None = None, **overrides):
        if config is None:
            config = self.config_class(**overrides)
        elif overrides:
            config = dataclasses.replace(config, **overrides)
        if not isinstance(config, self.config_class):
            raise TypeError(f"config must be a {self.config_class.__name__}, got {type(config).__name__}")
        self.config = config
        from .ppo import make_vec_env  # late import: ppo.py imports this module

        self.envs = make_vec_env(env, config.n_envs, config.env_kwargs)
        if self.envs.num_envs != config.n_envs:
            raise ValueError(f"config.n_envs={config.n_envs} but the given vector env has {self.envs.num_envs}")
        self.env_id = env if isinstance(env, str) else getattr(self.envs.spec, "id", None)
        self.pixels = is_pixel_space(self.envs.single_observation_space)
        self.run_dir = Path(run_dir) if run_dir is not None else None
        torch.manual_seed(config.seed)
        self.generator = torch.Generator().manual_seed(config.seed)  # minibatch order, SRL batches
        self._build()
        for module in self._modules().values():
            use_precision(module, getattr(config, "precision", "float32"))
        obs, _ = self.envs.reset(seed=config.seed)
        self._next_obs = torch.as_tensor(obs)
        self.global_step, self.update, self.total_updates = 0, 0, None
        self.history: list[dict] = []
        self._episode_return = np.zeros(config.n_envs)
        self._episode_length = np.zeros(config.n_envs, dtype=np.int64)
        self._finished: list[tuple[float, int]] = []
        self.recent_returns: deque = deque(maxlen=20)
        self._start_time = time.perf_counter()

    # -- to be provided ---------------------------------------------------------------------------------------------
    def _build(self):
        raise NotImplementedError

    def _iteration(self, update: int, n_updates: int) -> dict:
        raise NotImplementedError

    @property
    def policy(self) -> torch.nn.Module:
        """The module mapping observations to ``(logits, value, state)``."""
        raise NotImplementedError

    def _before_learning(self, progress_bar: bool) -> None:
        """Hook run at the start of ``learn`` (the decoupled baseline pretrains its SRL model here)."""

    def _extra_state(self) -> dict:
        """Subclass state for checkpoints, plain values only."""
        return {}

    def _restore_extra(self, state: dict) -> None:
        pass

    # -- bookkeeping shared by the subclasses -----------------------------------------------------------------------
    def _track_episodes(self, reward: torch.Tensor, ended: np.ndarray) -> None:
        self._episode_return += reward.numpy()
        self._episode_length += 1
        for i in np.flatnonzero(ended):
            self._finished.append((float(self._episode_return[i]), int(self._episode_length[i])))
            self.recent_returns.append(float(self._episode_return[i]))
            self._episode_return[i], self._episode_length[i] = 0.0, 0

    def _check_finite(self, loss: torch.Tensor, name: str) -> None:
        if not torch.isfinite(loss):
            raise NonFiniteLossError(f"{name} became {loss.item()} at update {self.update + 1} "
                                     f"(step {self.global_step}); training stopped")

    # -- the loop ----------------------------------------------------------------------------------------------------
    def learn(self, total_timesteps: int, callback: Callable | None = None, progress_bar: bool = False):
        """Train until ``total_timesteps`` environment steps (summed over envs) have been taken; returns self.

        ``callback(model) -> bool | None`` runs after every iteration; returning False stops training. A model
        loaded from a checkpoint continues where it stopped, towards the same total.
        """
        if isinstance(total_timesteps, bool) or not isinstance(total_timesteps, (int, np.integer)) \
                or total_timesteps < 1:
            raise ValueError(f"total_timesteps must be a positive int, got {total_timesteps!r}")
        n_updates = math.ceil(total_timesteps / self.config.batch_size)
        if self.total_updates is not None and self.update > 0 and n_updates != self.total_updates:
            raise ValueError(f"this model was trained towards {self.total_updates * self.config.batch_size} steps; "
                             f"resume with the same total_timesteps (the schedules depend on it)")
        self.total_updates = n_updates
        self._before_learning(progress_bar)
        bar = None
        if progress_bar:
            from tqdm.auto import tqdm
            bar = tqdm(total=n_updates * self.config.batch_size, initial=self.global_step, unit="step",
                       desc=f"{self.algorithm} {self.env_id}")
        try:
            while self.update < n_updates:
                # the last consistent state, written if this iteration fails; without a run folder there is
                # nowhere to write it, so it is not taken (a copy of every weight and Adam moment per iteration)
                snapshot = self._snapshot() if self.run_dir is not None else None
                try:
                    metrics = self._iteration(self.update + 1, n_updates)
                except BaseException:  # Ctrl-C, a crash, a non-finite loss: keep the last complete iteration
                    if snapshot is not None:
                        self._write_checkpoint(snapshot)
                    raise
                self.update += 1
                self.global_step += self.config.batch_size
                self._record(metrics)
                if bar is not None:
                    bar.update(self.config.batch_size)
                    if self.recent_returns:
                        bar.set_postfix(ret=f"{np.mean(self.recent_returns):.1f}")
                every = self.config.checkpoint_every
                if self.run_dir is not None and every and self.update % every == 0:
                    self._write_checkpoint(self._snapshot())
                try:
                    stop = callback is not None and callback(self) is False
                except BaseException:  # the iteration itself completed: keep it
                    self._write_checkpoint(self._snapshot())
                    raise
                if stop:
                    break
        finally:
            if bar is not None:
                bar.close()
        if self.run_dir is not None:
            self._write_checkpoint(self._snapshot())
        return self

    def elapsed_s(self) -> float:
        """Seconds of wall time since the model was built, or since it was loaded plus the time its checkpoint had
        recorded (the time lost between that checkpoint and the interruption is not counted)."""
        return time.perf_counter() - self._start_time

    def _record(self, metrics: dict) -> None:
        finished, self._finished = self._finished, []
        row = {"global_step": self.global_step, "update": self.update,
               "time_s": self.elapsed_s(),
               "charts/episodic_return": float(np.mean([r for r, _ in finished])) if finished else float("nan"),
               "charts/episodes": len(finished)}
        row.update(metrics)
        total = metrics.get("time/rollout_s", 0) + metrics.get("time/update_s", 0)
        row["charts/sps"] = self.config.batch_size / total if total > 0 else float("nan")
        self.history.append(row)

    # -- using a trained model --------------------------------------------------------------------------------------
    @torch.no_grad()
    def predict(self, obs, deterministic: bool = True):
        """Action(s) for one observation ``obs_shape`` or a batch ``(B, *obs_shape)``; returns ``(action, None)``."""
        obs_shape = self.envs.single_observation_space.shape
        batch = torch.as_tensor(np.asarray(obs))
        single = tuple(batch.shape) == tuple(obs_shape)
        if single:
            batch = batch[None]
        if tuple(batch.shape[1:]) != tuple(obs_shape):
            raise ValueError(f"obs must have shape {obs_shape} or (B, *{obs_shape}), got {tuple(batch.shape)}")
        logits = self.policy(batch)[0]
        action = logits.argmax(-1) if deterministic else torch.distributions.Categorical(logits=logits).sample()
        action = action.numpy()
        return (int(action[0]) if single else action), None

    def evaluate(self, n_episodes: int = 10, deterministic: bool = True, seed: int = 1_000_000) -> np.ndarray:
        """Returns of ``n_episodes`` full episodes on a fresh env (resets seeded ``seed + i``), ``(n_episodes,)``."""
        if self.env_id is None:
            raise ValueError("evaluate needs an env id; this model was built from an unnamed vector env")
        env = gym.make(self.env_id, **self.config.env_kwargs)
        returns = np.zeros(n_episodes)
        for i in range(n_episodes):
            obs, _ = env.reset(seed=seed + i)
            done = False
            while not done:
                action, _ = self.predict(obs, deterministic)
                obs, reward, terminated, truncated, _ = env.step(action)
                returns[i] += reward
                done = terminated or truncated
        env.close()
        return returns

    # -- checkpoints ------------------------------------------------------------------------------------------------
    def _modules(self) -> dict[str, torch.nn.Module]:
        """Named modules saved in a checkpoint (subclasses add their SRL model)."""
        return {"policy": self.policy}

    def _env_states(self) -> list | None:
        states = []
        for env in getattr(self.envs, "envs", []):
            world = env.unwrapped
            limit = _time_limit(env)
            if not hasattr(world, "get_state") or limit is None:
                return None
            states.append({"world": world.get_state(), "elapsed_steps": int(limit._elapsed_steps)})
        return states or None

    def _snapshot(self) -> dict:
        """Everything needed to continue exactly from here, as tensors and plain Python values."""
        return {
            "format": CHECKPOINT_FORMAT, "algorithm": self.algorithm, "env_id": self.env_id,
            "config": _to_plain(dataclasses.asdict(self.config)),
            "modules": {name: copy.deepcopy(m.state_dict()) for name, m in self._modules().items()},
            "optimizers": {name: copy.deepcopy(opt.state_dict()) for name, opt in self.optimizers.items()},
            "progress": {"global_step": self.global_step, "update": self.update,
                         "total_updates": self.total_updates},
            "rng": {"torch": torch.get_rng_state(), "generator": self.generator.get_state()},
            "next_obs": self._next_obs.clone(),
            "episodes": {"return": torch.as_tensor(self._episode_return.copy()),
                         "length": torch.as_tensor(self._episode_length.copy()),
                         "recent": list(self.recent_returns)},
            "env_states": self._env_states(),
            "history": [dict(row) for row in self.history],  # flat rows of numbers: no deepcopy needed (~40x faster)
            "extra": self._extra_state(),
        }

    def _write_checkpoint(self, snapshot: dict) -> None:
        if self.run_dir is None:
            return
        self.run_dir.mkdir(parents=True, exist_ok=True)
        tmp = self.run_dir / "checkpoint.pt.tmp"
        torch.save(snapshot, tmp)
        tmp.replace(self.run_dir / "checkpoint.pt")  # atomic: a crash mid-write never leaves half a file
        self._write_metrics(snapshot["history"])

    def _write_metrics(self, history: list[dict]) -> None:
        if not history:
            return
        keys = list(dict.fromkeys(k for row in history for k in row))
        with open(self.run_dir / "metrics.csv", "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=keys)
            writer.writeheader()
            writer.writerows(history)

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        torch.save(self._snapshot(), path)
        return path

    @classmethod
    def load(cls, path: str | Path, env=None, run_dir: str | Path | None = None):
        """Rebuild a model from ``save``'s file (or a run folder holding ``checkpoint.pt``) and restore its state."""
        path = checkpoint_path(path)
        return cls._from_checkpoint(read_checkpoint(path), path, env, run_dir)

    @classmethod
    def _from_checkpoint(cls, ckpt: dict, path: Path, env=None, run_dir=None):
        if ckpt["algorithm"] != cls.algorithm:
            raise ValueError(f"{path} holds a {ckpt['algorithm']!r} model; load it with that class, not {cls.__name__}")
        config = cls.config_class(**cls._saved_config(dict(ckpt["config"])))
        model = cls(env if env is not None else ckpt["env_id"], config, run_dir=run_dir or path.parent)
        model._restore(ckpt)
        return model

    @classmethod
    def _saved_config(cls, saved: dict) -> dict:
        """A checkpoint's config fields, with what a field added since then meant before it existed."""
        return saved

    def _restore(self, ckpt: dict) -> None:
        for name, module in self._modules().items():
            module.load_state_dict(ckpt["modules"][name])
        for name, optimizer in self.optimizers.items():
            optimizer.load_state_dict(ckpt["optimizers"][name])
        progress = ckpt["progress"]
        self.global_step, self.update, self.total_updates = (progress["global_step"], progress["update"],
                                                             progress["total_updates"])
        torch.set_rng_state(ckpt["rng"]["torch"])
        self.generator.set_state(ckpt["rng"]["generator"])
        self.history = list(ckpt["history"])
        # the clock goes on from the checkpoint's time, so that a resumed run's time_s counts its earlier sessions
        self._start_time = time.perf_counter() - (self.history[-1]["time_s"] if self.history else 0.0)
        self._restore_extra(ckpt["extra"])
        self._episode_return = ckpt["episodes"]["return"].numpy().copy()
        self._episode_length = ckpt["episodes"]["length"].numpy().copy()
        self.recent_returns = deque(ckpt["episodes"]["recent"], maxlen=self.recent_returns.maxlen)
        if ckpt["env_states"] is not None and len(getattr(self.envs, "envs", [])) == len(ckpt["env_states"]):
            for env, state in zip(self.envs.envs, ckpt["env_states"]):
                env.unwrapped.set_state(state["world"])
                _time_limit(env)._elapsed_steps = state["elapsed_steps"]
            self._next_obs = ckpt["next_obs"].clone()
        else:  # environments that cannot restore their state start fresh episodes
            obs, _ = self.envs.reset(seed=self.config.seed + self.update)
            self._next_obs = torch.as_tensor(obs)
            self._episode_return[:], self._episode_length[:] = 0.0, 0


def checkpoint_path(path: str | Path) -> Path:
    """``path`` itself, or ``path/checkpoint.pt`` for a run folder."""
    path = Path(path)
    return path / "checkpoint.pt" if path.is_dir() else path


def read_checkpoint(path: str | Path) -> dict:
    """A checkpoint file's contents, read as tensors and plain values only (``weights_only``: no pickles run)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"checkpoint {path} does not exist")
    try:
        ckpt = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # corrupted, truncated, or holding objects weights_only refuses
        raise ValueError(f"{path} is not a readable poar_lite checkpoint ({type(error).__name__}: {error})") from None
    if not isinstance(ckpt, dict) or ckpt.get("format") != CHECKPOINT_FORMAT:
        found = ckpt.get("format") if isinstance(ckpt, dict) else None
        raise ValueError(f"{path}: not a {CHECKPOINT_FORMAT} file (format={found!r})")
    return ckpt
