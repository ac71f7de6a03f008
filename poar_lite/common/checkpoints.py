"""Checkpoints: a learner's whole state as tensors and plain values, so that loading runs no pickles.

A checkpoint holds the networks, every optimizer, the progress towards the run's total (the schedules depend on
it), both RNG states, the observation the next rollout starts from, the running episodes, the environments' exact
states (the poar_lite envs can save them) and the metrics so far. Resuming from one gives the same numbers as a run
that was never stopped, on the same machine; environments that cannot save their state start fresh episodes.
"""
from __future__ import annotations

import copy
import dataclasses
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

from .logs import RunLog
from .vector_env import sub_envs

FORMAT = "poar_lite-checkpoint-v1"


def plain(value):
    """Nested config values -> what JSON and ``torch.load(weights_only=True)`` accept (tuples become lists)."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _time_limit(env: gym.Env):
    while env is not None:
        if isinstance(env, gym.wrappers.TimeLimit):
            return env
        env = getattr(env, "env", None)
    return None


def _env_states(envs) -> list | None:
    states = []
    for env in sub_envs(envs):
        world, limit = env.unwrapped, _time_limit(env)
        if not hasattr(world, "get_state") or limit is None:
            return None
        states.append({"world": world.get_state(), "elapsed_steps": int(limit._elapsed_steps)})
    return states or None


def snapshot(model) -> dict:
    """Everything ``model`` needs to continue exactly from here."""
    return {
        "format": FORMAT, "algorithm": model.algorithm, "env_id": model.env_id, "env_kwargs": plain(model.env_kwargs),
        "config": plain(dataclasses.asdict(model.config)),
        "modules": {name: copy.deepcopy(m.state_dict()) for name, m in model.modules.items()},
        "optimizers": {name: copy.deepcopy(opt.state_dict()) for name, opt in model.optimizers.items()},
        "progress": {"global_step": model.global_step, "update": model.update, "total_updates": model.total_updates},
        "rng": {"torch": torch.get_rng_state(), "generator": model.generator.get_state(),
                # a GPU model samples its actions with CUDA's generator
                **({"cuda": torch.cuda.get_rng_state(model.device)} if model.device.type == "cuda" else {})},
        "next_obs": model.next_obs.clone(),
        "episodes": {"return": torch.as_tensor(model.episode_stats.episode_returns.copy()),
                     "length": torch.as_tensor(model.episode_stats.episode_lengths.astype(np.int64)),
                     "recent": [float(r) for r in model.episode_stats.return_queue]},
        "env_states": _env_states(model.envs),
        "history": [dict(row) for row in model.history],  # flat rows of numbers: no deepcopy needed
        "extra": model.extra_state(),
    }


def restore(model, ckpt: dict) -> None:
    """Put a checkpoint's state into a freshly built ``model`` of the same class and config."""
    for name, module in model.modules.items():
        module.load_state_dict(ckpt["modules"][name])
    for name, optimizer in model.optimizers.items():
        optimizer.load_state_dict(ckpt["optimizers"][name])
    progress = ckpt["progress"]
    model.global_step, model.update, model.total_updates = (progress["global_step"], progress["update"],
                                                            progress["total_updates"])
    torch.set_rng_state(ckpt["rng"]["torch"])
    if "cuda" in ckpt["rng"] and model.device.type == "cuda":
        torch.cuda.set_rng_state(ckpt["rng"]["cuda"], model.device)
    model.generator.set_state(ckpt["rng"]["generator"])
    model.history = list(ckpt["history"])
    if model.run_dir is not None:  # the logs say what the checkpoint holds, not what a cut-off session added
        model.run_log = RunLog(model.run_dir, purge_step=model.global_step + 1)
        if model.history:
            model.run_log.rewrite(model.history)
        else:
            (model.run_dir / "metrics.csv").unlink(missing_ok=True)
    # the clock goes on from the checkpoint's time, so that a resumed run's time_s counts its earlier sessions
    model.start_time = time.perf_counter() - (model.history[-1]["time_s"] if model.history else 0.0)
    model.load_extra_state(ckpt["extra"])
    envs, stats = sub_envs(model.envs), model.episode_stats
    if ckpt["env_states"] is not None and len(envs) == len(ckpt["env_states"]):
        for env, state in zip(envs, ckpt["env_states"]):
            env.unwrapped.set_state(state["world"])
            _time_limit(env)._elapsed_steps = state["elapsed_steps"]
        model.next_obs = ckpt["next_obs"].clone()
        stats.episode_returns = ckpt["episodes"]["return"].numpy().copy()
        stats.episode_lengths = ckpt["episodes"]["length"].numpy().copy()
    else:  # environments that cannot restore their state start fresh episodes (the reset zeroes the statistics)
        obs, _ = model.envs.reset(seed=model.config.seed + model.update)
        model.next_obs = torch.as_tensor(obs)
    stats.return_queue.clear()
    stats.return_queue.extend(ckpt["episodes"]["recent"])


def write(run_dir: Path, snapshot: dict) -> None:
    """``run_dir/checkpoint.pt``, replaced atomically: a crash mid-write never leaves half a file."""
    run_dir.mkdir(parents=True, exist_ok=True)
    tmp = run_dir / "checkpoint.pt.tmp"
    torch.save(snapshot, tmp)
    tmp.replace(run_dir / "checkpoint.pt")


def checkpoint_path(path: str | Path) -> Path:
    """``path`` itself, or ``path/checkpoint.pt`` for a run folder."""
    path = Path(path)
    return path / "checkpoint.pt" if path.is_dir() else path


def read(path: str | Path) -> dict:
    """A checkpoint file's contents, read as tensors and plain values only (``weights_only``: no pickles run)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"checkpoint {path} does not exist")
    try:
        ckpt = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as error:  # corrupted, truncated, or holding objects weights_only refuses
        raise ValueError(f"{path} is not a readable poar_lite checkpoint ({type(error).__name__}: {error})") from None
    if not isinstance(ckpt, dict) or ckpt.get("format") != FORMAT:
        found = ckpt.get("format") if isinstance(ckpt, dict) else None
        raise ValueError(f"{path}: not a {FORMAT} file (format={found!r})")
    return ckpt
