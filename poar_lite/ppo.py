"""PPO (Schulman et al. 2017) from pixels or vectors, top to bottom: config, network, rollout, GAE, the clipped
losses, the minibatch epochs, the outer loop (``PPO.learn``). ``gae`` and ``clipped_losses`` work on tensors alone.

Iteration n of N: ``n_envs`` envs step ``n_steps`` times (the rollout); GAE turns rewards and values into advantages;
``n_epochs`` shuffled passes in ``n_minibatches`` minibatches take one Adam step each on L^CLIP + c_v L^VF - c_e S.
An episode cut by the time limit (*truncation*) is bootstrapped with gamma V of its true last observation, which the
``SAME_STEP`` vector env puts in ``info["final_obs"]``; a real ending (*termination*) is not. What surrounds the loop
(checkpoints, resume, metrics.csv, progress bar, callbacks, ``predict``, ``save``) is ``common/learner.py``'s.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Sequence

import gymnasium as gym
import numpy as np
import torch
from torch import nn

from .common.checks import check_fields
from .common.learner import Learner, set_learning_rate
from .common.speedups import sample_actions
from .common.vector_env import finished_episodes
from .encoder import (PRECISIONS, IdentityEncoder, is_pixel_space, make_encoder, make_mlp, orthogonal_init,
                      use_precision)
from .schedules import rl_learning_rate


@dataclass
class PPOConfig:
    """PPO's settings. Defaults are the original POAR implementation's (the paper's appendix differs on some)."""

    n_envs: int = 8
    """environments stepped in parallel (a synchronous vector env)"""
    n_steps: int = 128
    """steps per environment per rollout: a rollout holds n_envs * n_steps transitions"""
    n_epochs: int = 4
    """passes over each rollout"""
    n_minibatches: int = 4
    """minibatches per pass"""
    learning_rate: float = 2.5e-4
    """Adam step size at the start (lr1_0)"""
    anneal_lr: bool = True
    """decay the learning rate linearly to zero: lr1 = lr1_0 * (1 - (n - 1) / N) at update n of N"""
    gamma: float = 0.99
    """discount factor"""
    gae_lambda: float = 0.95
    """GAE's lambda: 0 is one-step TD, 1 is Monte Carlo"""
    clip_coef: float = 0.2
    """policy ratio clipping epsilon"""
    clip_value_loss: bool = True
    """clip the value update around the rollout's values too"""
    ent_coef: float = 0.01
    """weight of the entropy bonus"""
    vf_coef: float = 0.5
    """weight of the value loss"""
    max_grad_norm: float = 0.5
    """gradient norm clip of the RL update"""
    norm_adv: bool = True
    """normalise advantages per minibatch"""
    adam_eps: float = 1e-5
    """Adam's epsilon"""
    state_dim: int = 256
    """width of the state s = phi(o) that the heads read (pixels, or vectors with ``vector_net="shared"``)"""
    head_hidden: tuple = (64,)
    """hidden layers of the policy and value heads on s (not used by ``vector_net="separate"``)"""
    mlp_hidden: tuple = (64, 64)
    """hidden layers of the MLPs for vector observations"""
    vector_net: str = "separate"
    """vectors only: "separate" tanh MLPs for pi and V on s = o (SB3's MlpPolicy), or "shared": an MLP phi under both"""
    precision: str = "float32"
    """the pixel networks' compute: "float32" or "bfloat16" (CPU autocast; weights, heads and losses stay float32)"""
    device: str = "auto"
    """where the networks compute: "auto" (CUDA, then Apple's MPS, then the CPU), "cpu", "cuda", "cuda:1", "mps"."""
    seed: int = 0
    """seeds torch, the action sampling and the environments (env i gets seed + i)"""
    checkpoint_every: int = 20
    """write the run folder's checkpoint every this many updates (0: only at the end)"""
    env_kwargs: dict = field(default_factory=dict)
    """keyword arguments for gymnasium.make, e.g. {"random_target": False}"""

    def __post_init__(self):
        check_fields(self, positive_ints=("n_envs", "n_steps", "n_epochs", "n_minibatches", "state_dim"),
                     positive=("learning_rate", "adam_eps", "clip_coef"), unit=("gamma", "gae_lambda"),
                     non_negative=("ent_coef", "vf_coef", "max_grad_norm", "checkpoint_every"),
                     choices={"vector_net": ("separate", "shared"), "precision": PRECISIONS})
        if (self.n_envs * self.n_steps) % self.n_minibatches:
            raise ValueError(f"PPOConfig.n_minibatches={self.n_minibatches} must divide the rollout size "
                             f"n_envs * n_steps = {self.n_envs * self.n_steps}")
        if not isinstance(self.device, str) or self.device.split(":")[0] not in ("auto", "cpu", "cuda", "mps"):
            raise ValueError(f"PPOConfig.device={self.device!r}; choose 'auto', 'cpu', 'cuda', 'cuda:N' or 'mps'")
        if not isinstance(self.env_kwargs, dict):
            raise ValueError(f"PPOConfig.env_kwargs must be a dict, got {self.env_kwargs!r}")
        for name in ("head_hidden", "mlp_hidden"):
            widths = getattr(self, name)
            if not isinstance(widths, (tuple, list)) or not all(
                    isinstance(w, int) and not isinstance(w, bool) and w >= 1 for w in widths):
                raise ValueError(f"PPOConfig.{name} must be a list of positive layer widths, e.g. [64, 64], "
                                 f"got {widths!r}")
        self.head_hidden, self.mlp_hidden = tuple(self.head_hidden), tuple(self.mlp_hidden)

    @property
    def batch_size(self) -> int:
        return self.n_envs * self.n_steps

    @property
    def minibatch_size(self) -> int:
        return self.batch_size // self.n_minibatches


# -- the network ---------------------------------------------------------------------------------------------------
class ActorCritic(nn.Module):
    """phi, then pi(a|s) and V(s): ``obs (B, *obs_shape) -> logits (B, n_actions), value (B,), state (B, D)``.

    Orthogonal initialisation, as is usual for PPO: sqrt(2) under ReLUs, 0.01 on the policy's last layer (a
    near-uniform first policy) and 1 on the value's (a unit-scale first value).
    """

    def __init__(self, encoder: nn.Module, policy_head: nn.Module, value_head: nn.Module):
        super().__init__()
        self.encoder, self.policy_head, self.value_head = encoder, policy_head, value_head
        for head, last_gain in ((policy_head, 0.01), (value_head, 1.0)):
            linears = [m for m in head.modules() if isinstance(m, nn.Linear)]
            for layer in linears[:-1]:
                orthogonal_init(layer, np.sqrt(2))
            orthogonal_init(linears[-1], last_gain)

    def heads(self, state: torch.Tensor):
        """``(B, D) -> logits (B, n_actions), value (B,)``."""
        return self.policy_head(state), self.value_head(state).squeeze(-1)

    def forward(self, obs: torch.Tensor):
        state = self.encoder(obs)
        logits, value = self.heads(state)
        return logits, value, state


def state_heads(state_dim: int, n_actions: int, hidden: Sequence[int]) -> tuple[nn.Module, nn.Module]:
    """pi's and V's heads on a state s: a ReLU first (s itself stays linear, as the SRL priors want it), an MLP."""
    return (nn.Sequential(nn.ReLU(), make_mlp(state_dim, hidden, n_actions)),
            nn.Sequential(nn.ReLU(), make_mlp(state_dim, hidden, 1)))


def make_actor_critic(observation_space: gym.Space, n_actions: int, cfg: PPOConfig) -> ActorCritic:
    """Pixels (and ``vector_net="shared"``): phi under both heads. Vectors: pi and V as two separate tanh MLPs on
    the observation, s = o (Stable-Baselines3's ``MlpPolicy``): for a small input a shared trunk buys nothing, and
    the value loss (returns in the hundreds) would pull the policy's features around."""
    if not is_pixel_space(observation_space) and cfg.vector_net == "separate":
        if len(observation_space.shape) != 1:
            raise ValueError(f"PPOConfig.vector_net='separate' needs a 1-D observation space, got {observation_space}")
        width = observation_space.shape[0]
        return ActorCritic(IdentityEncoder(), make_mlp(width, cfg.mlp_hidden, n_actions, nn.Tanh),
                           make_mlp(width, cfg.mlp_hidden, 1, nn.Tanh))
    encoder = make_encoder(observation_space, cfg.state_dim, cfg.mlp_hidden)
    return ActorCritic(encoder, *state_heads(cfg.state_dim, n_actions, cfg.head_hidden))


# -- the rollout ---------------------------------------------------------------------------------------------------
@dataclass
class Rollout:
    """``n_steps`` T steps of ``n_envs`` N environments; tensors indexed (time, env)."""

    obs: torch.Tensor  # (T + 1, N, *obs_shape): frame t starts step t; frame T starts the next rollout
    actions: torch.Tensor  # (T, N) long: a_t ~ pi_old(.|o_t)
    logprobs: torch.Tensor  # (T, N): log pi_old(a_t|o_t)
    values: torch.Tensor  # (T, N): V_old(o_t)
    env_rewards: torch.Tensor  # (T, N): r_t as the environments gave them
    rewards: torch.Tensor  # (T, N): r_t, plus gamma V(final obs) where the time limit cut the episode
    done: torch.Tensor  # (T, N) bool: the episode ended at step t, so frame t + 1 is a new episode's first
    terminated: torch.Tensor  # (T, N) bool: it really ended (no bootstrap)
    last_value: torch.Tensor  # (N,): V(obs[T]), where the rollout was cut
    ground_truth: torch.Tensor | None = None  # (T, N, G): the world's coordinates at frame t + 1
    final_values: torch.Tensor | None = None  # (T, N): V(final obs) where the time limit cut the episode, else 0

    @property
    def truncated(self) -> torch.Tensor:
        """(T, N) bool: the time limit cut the episode at step t (an ending that is not a termination)."""
        return self.done & ~self.terminated

    def flat(self, advantages: torch.Tensor, returns: torch.Tensor) -> dict[str, torch.Tensor]:
        """The per-transition tensors as rows ``(T N, ...)``: row ``t N + i`` is env i at step t."""
        flat = lambda x: x.reshape(-1, *x.shape[2:])  # noqa: E731
        return {"obs": flat(self.obs[:-1]), "actions": flat(self.actions), "logprobs": flat(self.logprobs),
                "values": flat(self.values), "advantages": flat(advantages), "returns": flat(returns)}


# -- GAE -----------------------------------------------------------------------------------------------------------
def gae(rewards, values, done, last_value, gamma: float, lam: float):
    """Generalised advantage estimates and returns, ``(T, N)`` each, from ``(T, N)`` tensors and ``last_value (N,)``.

    delta_t = r_t + gamma V(o_t+1) (1 - done_t) - V(o_t);  A_t = delta_t + gamma lambda (1 - done_t) A_t+1;
    returns R_t = A_t + V(o_t). ``rewards`` already hold gamma V(final obs) on truncated steps, so ``done`` may cut
    every ending: o_t+1 of a finished episode is the next episode's first frame, never to be bootstrapped from.
    """
    T = rewards.shape[0]
    advantages = torch.zeros_like(rewards)
    next_advantage, next_value = torch.zeros_like(last_value), last_value
    for t in reversed(range(T)):
        keep = 1.0 - done[t].float()
        delta = rewards[t] + gamma * next_value * keep - values[t]
        next_advantage = delta + gamma * lam * keep * next_advantage
        advantages[t], next_value = next_advantage, values[t]
    return advantages, advantages + values


# -- the clipped losses --------------------------------------------------------------------------------------------
def clipped_surrogate(ratio, advantages, clip_coef: float):
    """The per-sample policy loss of L^CLIP, ``(B,)``: max(-A rho, -A clip(rho, 1 - eps, 1 + eps)), the clipped
    objective with its sign turned (a loss to minimise)."""
    return torch.max(-advantages * ratio, -advantages * ratio.clamp(1 - clip_coef, 1 + clip_coef))


def clipped_losses(logits, value, actions, old_logprobs, old_values, advantages, returns, clip_coef: float = 0.2,
                   norm_adv: bool = True, clip_value: bool = True,
                   surrogate=clipped_surrogate) -> dict[str, torch.Tensor]:
    """PPO's terms on a minibatch of B transitions: logits ``(B, n_actions)``, the rest ``(B,)``.

    With the ratio rho = pi(a|o) / pi_old(a|o) and advantages A (normalised over the minibatch if ``norm_adv``):
    ``policy_loss`` L^CLIP = mean max(-A rho, -A clip(rho, 1 - eps, 1 + eps)); ``value_loss`` L^VF =
    0.5 mean (V - R)^2 (the larger of that and the same around V_old clipped to +-eps if ``clip_value``); ``entropy``
    S = mean entropy of pi. Diagnostics, without gradient: ``approx_kl`` (mean (rho - 1) - log rho), ``clipfrac``.
    ``surrogate(ratio, advantages, clip_coef) -> (B,)``: the per-sample policy loss (default ``clipped_surrogate``).
    """
    logp_all = torch.log_softmax(logits, -1)
    logprobs = logp_all.gather(1, actions[:, None]).squeeze(1)
    entropy = -(logp_all.exp() * logp_all).sum(-1).mean()
    log_ratio = logprobs - old_logprobs
    ratio = log_ratio.exp()
    if norm_adv:
        advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
    policy_loss = surrogate(ratio, advantages, clip_coef).mean()
    if clip_value:
        clipped = old_values + (value - old_values).clamp(-clip_coef, clip_coef)
        value_loss = 0.5 * torch.max((value - returns) ** 2, (clipped - returns) ** 2).mean()
    else:
        value_loss = 0.5 * ((value - returns) ** 2).mean()
    with torch.no_grad():
        approx_kl = ((ratio - 1) - log_ratio).mean()
        clipfrac = ((ratio - 1).abs() > clip_coef).float().mean()
    return {"policy_loss": policy_loss, "value_loss": value_loss, "entropy": entropy, "approx_kl": approx_kl,
            "clipfrac": clipfrac}


def mean_metrics(logs: list[dict], batch: dict) -> dict:
    """The minibatches' metrics averaged, plus the explained variance 1 - Var(R - V) / Var(R) of the rollout."""
    out = {key: float(np.mean([m[key] for m in logs])) for key in logs[0]}
    y, v = batch["returns"].cpu().numpy(), batch["values"].cpu().numpy()
    out["losses/explained_variance"] = float(1 - np.var(y - v) / np.var(y)) if np.var(y) > 0 else float("nan")
    return out


class PPO(Learner):
    """PPO with Stable-Baselines3's API: ``PPO(env_id, config).learn(steps)``, ``predict``, ``save``, ``load``.

    Two public methods are there to be overridden by a subclass, so that your own GAE and objective train the
    agent: ``advantages(rollout)`` (the advantage estimates and returns) and ``surrogate(ratio, advantages)`` (the
    per-sample policy loss). POAR and the decoupled baseline inherit both.
    """

    algorithm = "ppo"
    config_class = PPOConfig

    def build(self):
        """The network and optimizer 1 (Adam on every parameter)."""
        cfg = self.config
        if not isinstance(self.envs.single_action_space, gym.spaces.Discrete):
            raise ValueError(f"PPO here handles Discrete actions; {self.env_id} has {self.envs.single_action_space}")
        self.agent = make_actor_critic(self.envs.single_observation_space, self.envs.single_action_space.n, cfg)
        use_precision(self.agent, cfg.precision)
        self.optimizers = {"rl": torch.optim.Adam(self.agent.parameters(), lr=cfg.learning_rate, eps=cfg.adam_eps)}
        self.modules = {"policy": self.agent}  # what a checkpoint saves

    @torch.no_grad()
    def collect_rollout(self) -> Rollout:
        """Step every env ``n_steps`` times with the current policy, from where the last rollout stopped."""
        cfg, envs, device = self.config, self.envs, self.device
        T, N = cfg.n_steps, cfg.n_envs  # the rollout is stored on the CPU, where the environments are
        obs = torch.empty((T + 1, N, *envs.single_observation_space.shape),
                          dtype=torch.uint8 if self.pixels else torch.float32)
        actions, logprobs = torch.empty((T, N), dtype=torch.long), torch.empty((T, N))
        rewards, values, env_rewards = torch.empty((T, N)), torch.empty((T, N)), torch.empty((T, N))
        final_values = torch.empty((T, N))
        done, terminated = torch.empty((T, N), dtype=torch.bool), torch.empty((T, N), dtype=torch.bool)
        ground_truth = []
        obs[0] = self.next_obs
        for t in range(T):
            logits, values[t], _ = self.agent(obs[t].to(device))
            actions[t], logprobs[t] = sample_actions(logits)  # a_t ~ pi(.|o_t), and log pi(a_t|o_t)
            next_obs, reward, term, trunc, infos = envs.step(actions[t].numpy())
            env_rewards[t] = reward = torch.as_tensor(reward, dtype=torch.float32)
            self.finished_episodes += finished_episodes(infos)
            rewards[t] = reward
            final_values[t] = 0.0
            cut = np.flatnonzero(trunc & ~term)
            if len(cut):  # the time limit: bootstrap from the episode's true last observation
                final = torch.as_tensor(np.stack(infos["final_obs"][cut]))
                final_values[t, cut] = self.agent(final.to(device))[1].cpu()
                rewards[t, cut] += cfg.gamma * final_values[t, cut]
            done[t], terminated[t] = torch.as_tensor(np.logical_or(term, trunc)), torch.as_tensor(term)
            obs[t + 1] = torch.as_tensor(next_obs)
            if "ground_truth" in infos:
                ground_truth.append(np.asarray(infos["ground_truth"], dtype=np.float32))
        self.next_obs = obs[T].clone()
        return Rollout(obs, actions, logprobs, values, env_rewards, rewards, done, terminated,
                       last_value=self.agent(obs[T].to(device))[1].cpu(),
                       ground_truth=torch.as_tensor(np.stack(ground_truth)) if len(ground_truth) == T else None,
                       final_values=final_values)

    def advantages(self, rollout: Rollout) -> tuple[torch.Tensor, torch.Tensor]:
        """GAE's advantages and returns, ``(T, N)`` each, from the rollout (``gae``; override to use your own)."""
        cfg = self.config
        return gae(rollout.rewards, rollout.values, rollout.done, rollout.last_value, cfg.gamma, cfg.gae_lambda)

    def minibatch_obs(self, obs: torch.Tensor) -> torch.Tensor:
        """The observations a minibatch step feeds the network, ``(B, *obs_shape)``: the rollout's own (override
        to change them, as ``augmentation.NaiveAugmentedPPO`` does)."""
        return obs

    def surrogate(self, ratio: torch.Tensor, advantages: torch.Tensor) -> torch.Tensor:
        """The per-sample policy loss ``(B,)`` from the ratios and (normalised) advantages ``(B,)`` of a minibatch
        (``clipped_surrogate``; override to use your own)."""
        return clipped_surrogate(ratio, advantages, self.config.clip_coef)

    def loss(self, logits, value, batch: dict, index: torch.Tensor):
        """L = L^CLIP + c_v L^VF - c_e S on the rows ``index`` of the flattened rollout; returns (L, metrics)."""
        cfg, index = self.config, index.to(batch["actions"].device)
        terms = clipped_losses(logits, value, batch["actions"][index], batch["logprobs"][index],
                               batch["values"][index], batch["advantages"][index], batch["returns"][index],
                               cfg.clip_coef, cfg.norm_adv, cfg.clip_value_loss,
                               surrogate=lambda ratio, advantages, _: self.surrogate(ratio, advantages))
        loss = terms["policy_loss"] + cfg.vf_coef * terms["value_loss"] - cfg.ent_coef * terms["entropy"]
        return loss, {f"losses/{name}": term.item() for name, term in terms.items()}

    def optimize(self, rollout: Rollout, advantages, returns, update: int, n_updates: int) -> dict:
        """The minibatch epochs: ``n_epochs`` shuffled passes over the rollout, one Adam step per minibatch."""
        cfg, optimizer = self.config, self.optimizers["rl"]
        batch = {name: rows.to(self.device) for name, rows in rollout.flat(advantages, returns).items()}
        logs = []
        for _ in range(cfg.n_epochs):
            order = torch.randperm(cfg.batch_size, generator=self.generator)
            for index in order.to(self.device).view(cfg.n_minibatches, cfg.minibatch_size):
                # index_select, not batch["obs"][index]: the same frames, far faster for uint8 pictures
                logits, value, _ = self.agent(self.minibatch_obs(batch["obs"].index_select(0, index)))
                loss, metrics = self.loss(logits, value, batch, index)
                self.check_finite(loss, "PPO loss")
                optimizer.zero_grad(set_to_none=True)
                loss.backward()
                nn.utils.clip_grad_norm_(self.agent.parameters(), cfg.max_grad_norm)
                optimizer.step()
                logs.append(metrics)
        return mean_metrics(logs, batch)

    def iteration(self, update: int, n_updates: int) -> dict:
        """Iteration n of N: rollout, GAE, the minibatch epochs; returns its metrics."""
        cfg = self.config
        set_learning_rate(self.optimizers["rl"], rl_learning_rate(cfg.learning_rate, update, n_updates,
                                                                  cfg.anneal_lr))
        start = time.perf_counter()
        self.last_rollout = rollout = self.collect_rollout()  # callbacks (the state graph) may look at it
        collected = time.perf_counter()
        advantages, returns = self.advantages(rollout)
        metrics = self.optimize(rollout, advantages, returns, update, n_updates)
        metrics.update({"time/rollout_s": collected - start, "time/update_s": time.perf_counter() - collected,
                        "charts/learning_rate": self.optimizers["rl"].param_groups[0]["lr"]})
        return metrics

    def learn(self, total_timesteps: int, callback=None, progress_bar: bool = False):
        """Train until ``total_timesteps`` env steps (all envs together); returns self. ``callback(model)`` runs
        after every iteration (False stops). ``iterations`` does the rest: checkpoints (also of the last complete
        iteration on Ctrl-C or an error), resuming a loaded model, metrics.csv, the progress bar."""
        for update, n_updates in self.iterations(total_timesteps, callback, progress_bar):
            self.log_iteration(self.iteration(update, n_updates))
        return self
