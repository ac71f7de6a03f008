"""What a trained run does: greedy and sampled episodes, how often the policy dithers, what its states hold.

``python -m poar_lite evaluate runs/grid/OmniRobotCircle/ppo-gt/seed0`` (a run folder or a ``checkpoint.pt``) prints

* the return of greedy (arg-max) and of sampled episodes: training curves are made of sampled actions, the grid's
  summaries of greedy ones, and the two can differ a lot;
* the *dither share*: the fraction of steps t whose action repeats the one of t - 2 but not the one of t - 1
  (A B A). A policy that alternates two moves all episode scores ~1, a policy that keeps a heading ~0;
* for pixel runs, how well the learned states s = phi(o) hold each ground-truth coordinate: a linear probe (ridge
  regression from all of s) fitted on half of ``--probe-episodes`` sampled episodes and scored (R^2) on the rest.
  1 means the coordinate can be read off s linearly, 0 means s says nothing about it (linearly);
* for pixel runs on an env with a scripted expert, whether s holds what the *decision* needs: a small MLP fitted on
  the same frames to the expert's action (computed from each frame's ground truth), scored on held-out episodes,
  next to the same probe fed the true coordinates and to always answering the commonest action. With a random
  target this separates "the states do not hold the task" from "RL has not found how to use them".
"""
from __future__ import annotations

import argparse
import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch

from ..common import checkpoints
from ..envs.experts import get_expert, run_episodes
from ..state_graph import encode
from .methods import LEARNERS


def load_run(path: str | Path):
    """The learner saved in ``path`` (a checkpoint file, or a run folder holding ``checkpoint.pt``), whatever its
    class; read once, tensors only (no pickles)."""
    path = checkpoints.checkpoint_path(path)
    ckpt = checkpoints.read(path)
    if ckpt["algorithm"] not in LEARNERS:
        raise ValueError(f"{path}: algorithm {ckpt['algorithm']!r} is not one of {list(LEARNERS)}")
    cls = LEARNERS[ckpt["algorithm"]]
    if not hasattr(cls, "from_checkpoint"):  # the SB3 baselines: their probes would need our learners' encoders
        raise ValueError(f"{path}: a {ckpt['algorithm']!r} run (a Stable-Baselines3 baseline); evaluate reads the "
                         "course's learners only; its final evaluation is in the run folder's summary.json")
    return cls.from_checkpoint(ckpt, path)


def dither_share(actions) -> float:
    """Fraction of steps t >= 2 with ``a_t == a_{t-2} != a_{t-1}``; ``actions`` ``(T,)`` ints, NaN if T < 3."""
    a = np.asarray(actions)
    if a.ndim != 1:
        raise ValueError(f"actions must be one episode's (T,) sequence, got shape {a.shape}")
    if len(a) < 3:
        return float("nan")
    return float(np.mean((a[2:] == a[:-2]) & (a[2:] != a[1:-1])))


def linear_probe_r2(train_states, train_truth, test_states, test_truth, ridge: float = 10.0) -> np.ndarray:
    """Held-out R^2 of a ridge regression from states ``(N, D)`` to ground truth ``(N, G)``, fitted on the train
    rows and scored on the test rows; ``(G,)``, 0 for a coordinate constant in the test rows.

    The states are standardised with the train rows' mean and spread, then ``ridge`` penalises the squared weights
    (not the intercept). Without the penalty a 230-dim state fitted on a few thousand correlated frames overfits and
    the held-out R^2 understates what the state holds; the benchmarks page has the figures."""
    from sklearn.linear_model import Ridge
    from sklearn.metrics import r2_score
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    probe = make_pipeline(StandardScaler(), Ridge(alpha=ridge))
    probe.fit(np.asarray(train_states, np.float64), np.asarray(train_truth, np.float64))
    truth = np.asarray(test_truth, np.float64)
    r2 = r2_score(truth, probe.predict(np.asarray(test_states, np.float64)), multioutput="raw_values")
    return np.where(np.ptp(truth, axis=0) > 0, r2, 0.0)  # a constant coordinate: nothing to explain


def play(model, n_episodes: int = 10, deterministic: bool = True, seed: int = 1_000_000) -> dict:
    """Run ``n_episodes`` on a fresh env (resets seeded ``seed + i``, sampling seeded ``seed``). Returns a dict:
    ``returns`` ``(n,)``, ``dither`` ``(n,)``, ``actions`` (one ``(T,)`` array per episode), ``obs`` ``(steps, ...)``
    uint8, ``ground_truth`` ``(steps, G)`` and ``episode`` ``(steps,)`` (which episode each frame is from)."""
    env = gym.make(model.env_id, **model.env_kwargs)
    try:
        with torch.random.fork_rng():  # the sampled actions draw from their own seeded stream, not the caller's
            torch.manual_seed(seed)
            returns, steps = run_episodes(env, model, n_episodes, seed, record=True, deterministic=deterministic)
        names = tuple(getattr(env.unwrapped, "ground_truth_names", ()))
    finally:
        env.close()
    episode = np.cumsum(steps["episode_starts"]) - 1
    actions = np.split(steps["actions"], np.flatnonzero(steps["episode_starts"])[1:])
    return {"names": names, "returns": returns, "dither": np.array([dither_share(a) for a in actions]),
            "actions": actions, "obs": steps["obs"], "ground_truth": steps["ground_truth"], "episode": episode}


def _fit_rows(played: dict) -> np.ndarray:
    """The probes' split: frames of even episodes fit, frames of odd ones score (a target is one episode's)."""
    even = played["episode"] % 2 == 0
    if even.all() or not even.any():
        raise ValueError("the probes need at least two episodes (they fit on even ones, score on odd ones)")
    return even


def state_probe(model, played: dict) -> dict[str, float] | None:
    """Held-out linear-probe R^2 of every ground-truth coordinate from the model's states on ``play``'s frames
    (fit on even episodes, score on odd ones); None for ground-truth runs (their input *is* the ground truth)."""
    if not model.pixels:
        return None
    states, even = encode(model, torch.as_tensor(played["obs"])), _fit_rows(played)
    r2 = linear_probe_r2(states[even], played["ground_truth"][even], states[~even], played["ground_truth"][~even])
    names = played["names"] or [f"g{i}" for i in range(len(r2))]
    return dict(zip(names, r2.tolist()))


def expert_action_probe(model, played: dict, seed: int = 0, untrained=None) -> dict[str, float] | None:
    """Held-out accuracy of an MLP (one hidden layer of 64) predicting the scripted expert's action at each of
    ``play``'s frames: from the model's states, from the true coordinates (what a perfect state allows), of always
    answering the commonest action, and (if ``untrained`` is a fresh model of the same kind) from the states of an
    encoder that has not learned anything. None for ground-truth runs and envs without an expert."""
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.neural_network import MLPClassifier
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    if not model.pixels:
        return None
    try:
        expert = get_expert(model.env_id)
    except ValueError:  # an env without a scripted expert
        return None
    truth = played["ground_truth"]
    labels, even = np.array([expert(g) for g in truth]), _fit_rows(played)

    def accuracy(inputs) -> float:
        probe = make_pipeline(StandardScaler(), MLPClassifier((64,), max_iter=500, random_state=seed))
        with warnings.catch_warnings():  # not converged to the last digit within 500 epochs: fine for a probe
            warnings.simplefilter("ignore", ConvergenceWarning)
            return float(probe.fit(inputs[even], labels[even]).score(inputs[~even], labels[~even]))

    frames = torch.as_tensor(played["obs"])
    commonest = np.bincount(labels[even]).argmax()
    out = {"states": accuracy(encode(model, frames)), "ground_truth": accuracy(truth),
           "commonest": float(np.mean(labels[~even] == commonest))}
    if untrained is not None:
        out["untrained"] = accuracy(encode(untrained, frames))
    return out


def report(path: str | Path, n_episodes: int = 10, probe_episodes: int = 40, seed: int = 1_000_000) -> str:
    """The text ``python -m poar_lite evaluate`` prints for one run: returns over ``n_episodes`` greedy and sampled
    episodes, then the probes on ``probe_episodes`` further sampled episodes (each target position is one episode's,
    so the probes need a few dozen to generalise across targets)."""
    model = load_run(path)
    lines = [f"{path}: {model.algorithm} on {model.env_id}, trained {model.global_step} steps"]
    for mode, deterministic in (("greedy", True), ("sampled", False)):
        played = play(model, n_episodes, deterministic, seed)
        r, d = played["returns"], played["dither"]
        counts = np.bincount(np.concatenate(played["actions"]), minlength=model.envs.single_action_space.n)
        lines.append(f"  {mode:8s} return {r.mean():8.1f} +- {r.std():6.1f}   dither share {np.nanmean(d):.2f}   "
                     f"action shares {np.round(counts / counts.sum(), 2).tolist()}")
    if not model.pixels:
        return "\n".join(lines)
    played = play(model, probe_episodes, deterministic=False, seed=seed + 10_000)
    probe = state_probe(model, played)
    lines.append(f"  linear probe R^2 of s ({probe_episodes} sampled episodes, half held out): "
                 + ", ".join(f"{name} {value:.2f}" for name, value in probe.items()))
    untrained = type(model)(model.env_id, model.config)  # same architecture and seed, no training
    actions = expert_action_probe(model, played, untrained=untrained)
    if actions is not None:
        lines.append(f"  expert's action from s (MLP probe, held out): {actions['states']:.2f}   from an untrained "
                     f"encoder's s {actions['untrained']:.2f}   from the true coordinates {actions['ground_truth']:.2f}"
                     f"   always the commonest {actions['commonest']:.2f}")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m poar_lite evaluate", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="run folders or checkpoint files")
    parser.add_argument("--episodes", type=int, default=10, help="episodes per mode (greedy, sampled)")
    parser.add_argument("--probe-episodes", type=int, default=40, help="sampled episodes the probes use")
    parser.add_argument("--seed", type=int, default=1_000_000, help="first reset seed (the grid evaluates from here)")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be >= 1, got {args.episodes}")
    if args.probe_episodes < 2:
        parser.error(f"--probe-episodes must be >= 2 (the probes fit on half of them), got {args.probe_episodes}")
    for path in args.runs:
        print(report(path, args.episodes, args.probe_episodes, args.seed), flush=True)
    return 0
