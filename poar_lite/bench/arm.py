"""Does ground-truth PPO learn the arm, and is it the task or our PPO that sets the difficulty?

Trains PPO on ``ArmButton-v0`` with ``obs_mode="state"`` (random button, random start) for ``--steps`` steps, ours
(``ppo-gt``'s settings) and Stable-Baselines3's (``MlpPolicy`` with the same settings, ``bench/sb3.py``), with the
state in metres (``scale_state=False``, the env as it was) and rescaled to [-1, 1] (the default), and prints the
greedy return of each (10 episodes) against the scripted expert's::

    python -m poar_lite.bench.arm                 # 3 seeds rescaled, 1 in metres, 300k steps: ~30 min on a core

Each finished run is a line of ``--out`` (JSON), and a second call skips the runs already there.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

from .. import PPO, PPOConfig
from ..envs.experts import expert_return
from .sb3 import N_ENVS, sb3_ppo

ENV = "poar_lite/ArmButton-v0"


def greedy_returns(act, scale_state: bool, n_episodes: int = 10, seed: int = 1_000_000) -> np.ndarray:
    """Returns of ``n_episodes`` greedy episodes, ``act(obs) -> action``, resets seeded ``seed + i``."""
    env = gym.make(ENV, obs_mode="state", scale_state=scale_state)
    returns = []
    for i in range(n_episodes):
        obs, _ = env.reset(seed=seed + i)
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(int(act(obs)))
            total, done = total + reward, terminated or truncated
        returns.append(total)
    return np.array(returns)


def train(peer: str, scale_state: bool, seed: int, steps: int) -> dict:
    """One run; its greedy returns and wall time."""
    env_kwargs = {"obs_mode": "state", "scale_state": scale_state}
    start = time.perf_counter()
    if peer == "ours":
        model = PPO(ENV, PPOConfig(seed=seed, env_kwargs=env_kwargs, checkpoint_every=0))
        model.learn(steps, progress_bar=False)
        act = lambda obs: model.predict(obs, deterministic=True)[0]  # noqa: E731
    else:
        model = sb3_ppo("MlpPolicy", ENV, seed=seed, env_kwargs=env_kwargs)
        if model is None:
            raise SystemExit("Stable-Baselines3 is missing: pip install -e '.[bench]'")
        model.learn(steps)
        act = lambda obs: model.predict(obs, deterministic=True)[0]  # noqa: E731
    seconds = time.perf_counter() - start
    returns = greedy_returns(act, scale_state)
    return {"peer": peer, "scale_state": scale_state, "seed": seed, "steps": steps, "greedy": float(returns.mean()),
            "greedy_std": float(returns.std()), "wall_time_s": round(seconds, 1)}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m poar_lite.bench.arm", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=300_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2], help="seeds with the rescaled state")
    parser.add_argument("--metre-seeds", type=int, nargs="*", default=[0], help="seeds with the state in metres")
    parser.add_argument("--out", default="runs/bench/arm_state.jsonl")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    done = [json.loads(line) for line in out.read_text().splitlines()] if out.is_file() else []
    todo = [(peer, scale, seed) for scale, seeds in ((True, args.seeds), (False, args.metre_seeds))
            for seed in seeds for peer in ("ours", "sb3")]
    for peer, scale, seed in todo:
        if any((r["peer"], r["scale_state"], r["seed"], r["steps"]) == (peer, scale, seed, args.steps) for r in done):
            continue
        row = train(peer, scale, seed, args.steps)
        print(json.dumps(row), flush=True)
        done.append(row)
        with open(out, "a") as handle:
            handle.write(json.dumps(row) + "\n")
    expert = expert_return(ENV)
    print(f"\nground-truth PPO on {ENV}, {args.steps} steps, {N_ENVS} envs; greedy return over 10 episodes "
          f"(scripted expert: {expert:.1f})\n")
    print("| state | peer | seeds | greedy return | / expert | wall time per run |\n|---|---|---|---|---|---|")
    for scale in (True, False):
        for peer in ("ours", "sb3"):
            rows = [r for r in done if (r["peer"], r["scale_state"], r["steps"]) == (peer, scale, args.steps)]
            if rows:
                g = np.array([r["greedy"] for r in rows])
                wall = np.mean([r["wall_time_s"] for r in rows])
                print(f"| {'[-1, 1]' if scale else 'metres'} | {peer} | {len(rows)} | {g.mean():.1f} +- {g.std():.1f} "
                      f"| {g.mean() / expert:.2f} | {wall:.0f} s |")


if __name__ == "__main__":
    main()
