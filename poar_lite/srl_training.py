"""Offline SRL: collect frames with a random policy, then fit the SRL model on them (the decoupled baseline's first
half, and a quick way to look at what each prior learns).

Frames are stored as one sequence ``obs[0..N]``: transition t goes from frame t to frame t+1 with ``actions[t]`` and
``rewards[t]``. When step t ends an episode (terminated or truncated), the env is reset and frame t+1 is the new
episode's first frame, so transition t crosses a reset: ``valid[t]`` is False and the priors on transitions skip it.
The final frame of the old episode is kept aside in ``final_obs`` (the reconstruction prior does not need it).
"""
from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np
import torch
from tqdm import tqdm  # text, not a widget: it shows in every front end and in the book

from .srl import SRLModel


@dataclass
class Transitions:
    """``N`` random-policy transitions as a sequence of ``N + 1`` frames (arrays, first axis time).

    obs ``(N+1, *obs_shape)`` uint8 or float32; actions ``(N,)`` int64 or ``(N, A)`` float32; rewards ``(N,)``
    float32; ground_truth ``(N+1, G)`` float32 (``info["ground_truth"]``, or the observation itself for vector envs
    without one; ``None`` if neither); valid ``(N,)`` bool, False where transition t crosses a reset;
    episode_starts ``(N+1,)`` bool, True on each episode's first frame; final_obs {t: last frame of the episode
    that ended at step t}.
    """

    obs: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    ground_truth: np.ndarray | None
    valid: np.ndarray
    episode_starts: np.ndarray
    final_obs: dict

    def __len__(self) -> int:
        """Number of transitions N."""
        return len(self.actions)


def _ground_truth(info: dict, obs: np.ndarray):
    if "ground_truth" in info:
        return np.asarray(info["ground_truth"], np.float32)
    if obs.ndim == 1 and obs.dtype != np.uint8:  # a vector env's observation is its ground truth (CartPole)
        return obs.astype(np.float32)
    return None


def collect_random_transitions(env_id_or_env, n_steps: int, seed: int = 0, **env_kwargs) -> Transitions:
    """Run a uniform random policy for ``n_steps`` steps on one env; returns ``Transitions`` with N = n_steps.

    ``env_id_or_env``: a Gymnasium id (made with ``env_kwargs``, closed afterwards) or an env (left open).
    Same seed, same data: the env is reset with ``seed`` once and its action space seeded with it.
    """
    if isinstance(n_steps, bool) or not isinstance(n_steps, (int, np.integer)) or n_steps < 1:
        raise ValueError(f"n_steps must be a positive integer, got {n_steps!r}")
    owns_env = isinstance(env_id_or_env, str)
    if owns_env:
        env = gym.make(env_id_or_env, **env_kwargs)
    elif env_kwargs:
        raise ValueError(f"env_kwargs {sorted(env_kwargs)} only apply when an env id is given, not an env")
    else:
        env = env_id_or_env
    try:
        env.action_space.seed(seed)
        obs, info = env.reset(seed=seed)
        obs = np.asarray(obs)
        first_truth = _ground_truth(info, obs)
        frames = np.empty((n_steps + 1, *obs.shape), obs.dtype)
        truths = None if first_truth is None else np.empty((n_steps + 1, *first_truth.shape), np.float32)
        sample = np.asarray(env.action_space.sample())
        actions = np.empty((n_steps, *sample.shape), np.int64 if sample.dtype.kind in "iu" else np.float32)
        rewards = np.empty(n_steps, np.float32)
        valid = np.ones(n_steps, bool)
        starts = np.zeros(n_steps + 1, bool)
        starts[0] = True
        final_obs = {}
        frames[0] = obs
        if truths is not None:
            truths[0] = first_truth
        for t in range(n_steps):
            action = env.action_space.sample()
            obs, reward, terminated, truncated, info = env.step(action)
            actions[t], rewards[t] = action, reward
            if terminated or truncated:
                # Gymnasium 1.x: a single env never resets itself; the next frame is the next episode's first
                final_obs[t] = np.asarray(obs)
                obs, info = env.reset()
                valid[t], starts[t + 1] = False, True
            frames[t + 1] = obs
            if truths is not None:
                truths[t + 1] = _ground_truth(info, np.asarray(obs))
    finally:
        if owns_env:
            env.close()
    return Transitions(frames, actions, rewards, truths, valid, starts, final_obs)


def sample_windows(n_transitions: int, batch_size: int, window: int, rng: np.random.Generator) -> np.ndarray:
    """Start indices ``(batch_size // window,)`` of random windows of ``window`` consecutive transitions."""
    if not 1 <= window <= n_transitions:
        raise ValueError(f"window must be between 1 and the number of transitions ({n_transitions}), got {window}")
    if batch_size < window or batch_size % window:
        raise ValueError(f"batch_size ({batch_size}) must be a positive multiple of window ({window})")
    return rng.integers(0, n_transitions - window + 1, batch_size // window)


def train_srl(model: SRLModel, data: Transitions, steps: int = 1000, batch_size: int = 256, lr: float = 5e-4,
              seed: int = 0, window: int = 8, domain_samples=None, progress_bar: bool = True,
              reconstruct_every: int = 1) -> dict:
    """Fit ``model`` to ``data`` with Adam for ``steps`` steps; returns {"total" and each prior: (steps,) losses}.

    A batch is ``batch_size // window`` random windows of ``window`` consecutive transitions, so every frame is
    encoded once per batch (``SRLModel.loss_from_sequence``): a batch of 256 transitions in windows of 8 costs 288
    frames, not 512. Shorter windows give more varied batches, longer ones cheaper batches.
    Transitions across a reset are masked out. ``reconstruct_every=k`` decodes every k-th frame of a batch (the
    decoder is most of a step's cost; ``SRLModel.loss_on_states``). Same model initialisation and seed, same result.
    """
    if isinstance(steps, bool) or not isinstance(steps, (int, np.integer)) or steps < 1:
        raise ValueError(f"steps must be a positive integer, got {steps!r}")
    if not lr > 0:
        raise ValueError(f"lr must be positive, got {lr!r}")
    rng = np.random.default_rng(seed)
    optimizer = torch.optim.Adam(model.parameters(), lr=lr)
    offsets = np.arange(window)
    history = {name: np.empty(steps, np.float32) for name in ("total", *model.layout.names)}
    model.train()
    for step in tqdm(range(steps), desc="SRL", disable=not progress_bar):
        starts = sample_windows(len(data), batch_size, window, rng)
        transitions = starts[:, None] + offsets  # (windows, window) transition indices
        frames = np.concatenate([transitions, transitions[:, -1:] + 1], axis=1)  # (windows, window + 1)
        total, losses = model.loss_from_sequence(data.obs[frames], data.actions[transitions],
                                                 data.rewards[transitions], data.valid[transitions],
                                                 domain_samples=domain_samples, reconstruct_every=reconstruct_every)
        optimizer.zero_grad(set_to_none=True)
        total.backward()
        optimizer.step()
        model.after_step()
        history["total"][step] = total.item()
        for name, value in losses.items():
            history[name][step] = value.item()
    model.eval()
    return history
