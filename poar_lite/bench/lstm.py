"""Why PPO-LSTM (sb3-contrib's ``RecurrentPPO``) learns neither pixel task in 100k steps: is it the LSTM itself?

On the ground-truth reaching task (``MobileRobot-v0``, fixed target, ``obs_mode="state"``), which our PPO and SB3's
PPO solve within 100k steps, trains SB3's PPO (``MlpPolicy``) and ``RecurrentPPO`` (``MlpLstmPolicy``, one LSTM of
256 units under both heads, as the grid's pixel PPO-LSTM) with the same settings (``bench/sb3.py``), and prints each
one's greedy return (10 episodes, the LSTM's state carried through each episode) against the scripted expert's::

    python -m poar_lite.bench.lstm        # 2 seeds, 100k steps each: ~40 min on a core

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

from ..envs.experts import expert_return
from .sb3 import N_ENVS, SETTINGS, sb3_ppo

ENV = "poar_lite/MobileRobot-v0"
ENV_KWARGS = {"obs_mode": "state", "random_target": False}
PEERS = ("ppo", "ppo-lstm")


def greedy_returns(model, n_episodes: int = 10, seed: int = 1_000_000) -> np.ndarray:
    """Returns of ``n_episodes`` greedy episodes of an SB3 model (recurrent or not), resets seeded ``seed + i``."""
    env = gym.make(ENV, **ENV_KWARGS)
    returns = []
    for i in range(n_episodes):
        obs, _ = env.reset(seed=seed + i)
        state, start, total, done = None, np.array([True]), 0.0, False
        while not done:
            action, state = model.predict(obs, state=state, episode_start=start, deterministic=True)
            obs, reward, terminated, truncated, _ = env.step(int(action))
            total, done, start = total + reward, terminated or truncated, np.array([False])
        returns.append(total)
    return np.array(returns)


def build(peer: str, seed: int):
    if peer == "ppo":
        model = sb3_ppo("MlpPolicy", ENV, seed=seed, env_kwargs=ENV_KWARGS)
        if model is None:
            raise SystemExit("Stable-Baselines3 is missing: pip install -e '.[bench]'")
        return model
    try:
        from sb3_contrib import RecurrentPPO
        from stable_baselines3.common.env_util import make_vec_env
    except ImportError:
        raise SystemExit("sb3-contrib is missing: pip install -e '.[bench]'") from None
    envs = make_vec_env(ENV, n_envs=N_ENVS, seed=seed, env_kwargs=ENV_KWARGS)
    policy_kwargs = dict(lstm_hidden_size=256, shared_lstm=True, enable_critic_lstm=False)
    return RecurrentPPO("MlpLstmPolicy", envs, **SETTINGS, policy_kwargs=policy_kwargs, seed=seed, device="cpu",
                        verbose=0)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m poar_lite.bench.lstm", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--peers", nargs="+", choices=PEERS, default=list(PEERS))
    parser.add_argument("--out", default="runs/bench/lstm_state.jsonl")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    done = [json.loads(line) for line in out.read_text().splitlines()] if out.is_file() else []
    for seed in args.seeds:
        for peer in args.peers:
            if any((r["peer"], r["seed"], r["steps"]) == (peer, seed, args.steps) for r in done):
                continue
            start = time.perf_counter()
            model = build(peer, seed)
            model.learn(args.steps)
            returns = greedy_returns(model)
            row = {"peer": peer, "seed": seed, "steps": args.steps, "greedy": float(returns.mean()),
                   "greedy_std": float(returns.std()), "wall_time_s": round(time.perf_counter() - start, 1)}
            print(json.dumps(row), flush=True)
            done.append(row)
            with open(out, "a") as handle:
                handle.write(json.dumps(row) + "\n")
    expert = expert_return(ENV, ENV_KWARGS)
    print(f"\nSB3 on {ENV} (fixed target, ground truth), {args.steps} steps, {N_ENVS} envs; greedy return over 10 "
          f"episodes (scripted expert: {expert:.1f})\n")
    print("| peer | seeds | greedy return | / expert | wall time per run |\n|---|---|---|---|---|")
    for peer in PEERS:
        rows = [r for r in done if (r["peer"], r["steps"]) == (peer, args.steps)]
        if rows:
            g = np.array([r["greedy"] for r in rows])
            print(f"| {peer} | {len(rows)} | {g.mean():.1f} +- {g.std():.1f} | {g.mean() / expert:.2f} "
                  f"| {np.mean([r['wall_time_s'] for r in rows]):.0f} s |")


if __name__ == "__main__":
    main()
