"""PPO (Schulman et al. 2017) from pixels or from vectors, written to be read top to bottom.

One iteration of ``learn``:

1. **rollout**: ``n_envs`` environments step ``n_steps`` times with the current policy;
2. **advantages**: generalised advantage estimation (GAE) over the rollout. An episode cut by the time limit
   (*truncation*) is bootstrapped with the value of its last observation; a real ending (*termination*) is not;
3. **update**: ``n_epochs`` passes over the rollout in ``n_minibatches`` minibatches, minimising the clipped policy
   loss, the (clipped) value loss and minus the entropy bonus, with the gradient norm clipped.

The network, from pixels, is an encoder phi (a CNN, ``encoder.py``) giving a state s, and two small heads on s: the
policy pi(a|s) and the value V(s). POAR (``poar.py``) reuses all of this and adds the SRL priors. From vectors (the
ground-truth baseline, CartPole) it is by default the standard layout of a vector PPO instead: two separate tanh MLPs
on the observation (``vector_net``).

Gymnasium 1.x vector envs reset a finished sub-environment by themselves. We ask for the ``SAME_STEP`` mode: the
observation returned for a finished env is already the next episode's first, and the true last observation is in
``info["final_obs"]``, which is what a truncated episode is bootstrapped from.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Sequence

import gymnasium as gym
import numpy as np
import torch
from torch import nn

from .encoder import PRECISIONS, make_encoder, make_mlp
from .schedules import rl_learning_rate
from .training import Trainer


VECTOR_NETS = ("separate", "shared")


@dataclass
class PPOConfig:
    """PPO's settings. Defaults are the original POAR code's (DESIGN.md section 4) unless noted."""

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
    """vector observations only. ``"separate"``: pi and V are two tanh MLPs of ``mlp_hidden`` on the observation
    itself (s = o), Stable-Baselines3's ``MlpPolicy``; ``"shared"``: the pixel network's layout, an MLP encoder phi
    (ReLU, ``state_dim`` out) under both heads"""
    precision: str = "float32"
    """what the pixel encoder (and POAR's decoder) compute in: "float32", or "bfloat16" (CPU autocast: weights,
    gradients, heads and losses stay float32). On CPUs with bfloat16 units (Intel AMX / AVX512-BF16) it trained
    PPO ~1.4x and POAR ~1.3x as many steps/s as float32 (``python -m poar_lite.bench_rl``, README); elsewhere it is
    slower. On the fixed target (``grid --experiment precision``, notebook 09, 3 seeds) pixel PPO learned about as
    well in bfloat16, but POAR learned worse (regret 0.96 against 0.75 of pixel PPO's): keep POAR in float32"""
    seed: int = 0
    """seeds torch, the action sampling and the environments (env i gets seed + i)"""
    checkpoint_every: int = 20
    """write the run folder's checkpoint every this many updates (0: only at the end)"""
    env_kwargs: dict = field(default_factory=dict)
    """keyword arguments for gymnasium.make, e.g. {"random_target": False}"""

    def __post_init__(self):
        positive_ints = ("n_envs", "n_steps", "n_epochs", "n_minibatches", "state_dim")
        for name in positive_ints:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"PPOConfig.{name} must be a positive int, got {value!r}")
        if (self.n_envs * self.n_steps) % self.n_minibatches:
            raise ValueError(f"PPOConfig.n_minibatches={self.n_minibatches} must divide the rollout size "
                             f"n_envs * n_steps = {self.n_envs * self.n_steps}")
        for name in ("learning_rate", "adam_eps", "clip_coef"):
            if not getattr(self, name) > 0:
                raise ValueError(f"PPOConfig.{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("gamma", "gae_lambda"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"PPOConfig.{name} must be in [0, 1], got {getattr(self, name)!r}")
        for name in ("ent_coef", "vf_coef", "max_grad_norm", "checkpoint_every"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"PPOConfig.{name} must be >= 0, got {getattr(self, name)!r}")
        self.head_hidden, self.mlp_hidden = tuple(self.head_hidden), tuple(self.mlp_hidden)
        if self.vector_net not in VECTOR_NETS:
            raise ValueError(f"PPOConfig.vector_net={self.vector_net!r}; choose one of {VECTOR_NETS}")
        if self.precision not in PRECISIONS:
            raise ValueError(f"PPOConfig.precision={self.precision!r}; choose one of {PRECISIONS}")
        if not isinstance(self.env_kwargs, dict):
            raise ValueError(f"PPOConfig.env_kwargs must be a dict, got {self.env_kwargs!r}")

    @property
    def batch_size(self) -> int:
        return self.n_envs * self.n_steps

    @property
    def minibatch_size(self) -> int:
        return self.batch_size // self.n_minibatches


def layer_init(layer: nn.Module, gain: float) -> nn.Module:
    """Orthogonal weights, zero biases: the usual PPO initialisation."""
    nn.init.orthogonal_(layer.weight, gain)
    nn.init.zeros_(layer.bias)
    return layer


class ActorCritic(nn.Module):
    """phi, then pi(a|s) and V(s): ``obs (B, *obs_shape) -> logits (B, n_actions), value (B,), state (B, D)``."""

    def __init__(self, encoder: nn.Module, state_dim: int, n_actions: int, head_hidden: Sequence[int]):
        super().__init__()
        self.encoder = encoder
        # a ReLU first: the state itself is linear (no activation), as the SRL priors want it
        self.policy_head = nn.Sequential(nn.ReLU(), make_mlp(state_dim, head_hidden, n_actions))
        self.value_head = nn.Sequential(nn.ReLU(), make_mlp(state_dim, head_hidden, 1))
        self._init_heads()

    def _init_heads(self):
        for head, last_gain in ((self.policy_head, 0.01), (self.value_head, 1.0)):
            linears = [m for m in head.modules() if isinstance(m, nn.Linear)]
            for layer in linears[:-1]:
                layer_init(layer, np.sqrt(2))
            layer_init(linears[-1], last_gain)  # a near-uniform first policy, a unit-scale value

    def heads(self, state: torch.Tensor):
        return self.policy_head(state), self.value_head(state).squeeze(-1)

    def forward(self, obs: torch.Tensor):
        state = self.encoder(obs)
        logits, value = self.heads(state)
        return logits, value, state


class AsFloat(nn.Module):
    """The identity encoder of ``SeparateMLPActorCritic``: s = o, as float32 (a caller may pass float64 or ints)."""

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        return obs.to(torch.float32)


class SeparateMLPActorCritic(ActorCritic):
    """For vector observations: pi and V as two separate tanh MLPs on the observation, s = o (the layout of
    Stable-Baselines3's ``MlpPolicy``). ``obs (B, obs_dim) -> logits (B, n_actions), value (B,), state (B, obs_dim)``.

    Why not one shared trunk as for pixels: there the CNN is worth sharing, here it is small, and the value loss
    (returns in the hundreds) would pull the policy's features around. Measured on MobileRobot's ground truth, fixed
    target, the grid's 3 seeds of 100k steps: greedy return 139 +- 57 shared, 244 +- 0 separate (the expert's 244).
    """

    def __init__(self, obs_dim: int, n_actions: int, hidden: Sequence[int]):
        nn.Module.__init__(self)
        self.encoder = AsFloat()
        self.policy_head = make_mlp(obs_dim, hidden, n_actions, nn.Tanh)
        self.value_head = make_mlp(obs_dim, hidden, 1, nn.Tanh)
        self._init_heads()


def make_vec_env(env: str | gym.vector.VectorEnv, n_envs: int, env_kwargs: dict) -> gym.vector.VectorEnv:
    """``n_envs`` copies of ``env`` (an id) in one process, resetting finished episodes in the same step."""
    if isinstance(env, gym.vector.VectorEnv):
        return env
    if not isinstance(env, str):
        raise TypeError(f"env must be a Gymnasium id or a VectorEnv, got {type(env).__name__}")
    return gym.make_vec(env, num_envs=n_envs, vectorization_mode="sync",
                        vector_kwargs={"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP}, **env_kwargs)


class PPO(Trainer):
    """PPO with the Stable-Baselines3-shaped API of ``Trainer``: ``learn``, ``predict``, ``evaluate``, ``save``, ``load``."""

    algorithm = "ppo"
    config_class = PPOConfig

    # -- construction ---------------------------------------------------------------------------------------------
    def _build(self):
        cfg = self.config
        if not isinstance(self.envs.single_action_space, gym.spaces.Discrete):
            raise ValueError(f"PPO here handles Discrete actions; {self.env_id} has {self.envs.single_action_space}")
        space, n_actions = self.envs.single_observation_space, self.envs.single_action_space.n
        if not self.pixels and cfg.vector_net == "separate":
            if len(space.shape) != 1:
                raise ValueError(f"PPOConfig.vector_net='separate' needs a 1-D observation space, got {space}")
            self.agent = SeparateMLPActorCritic(space.shape[0], n_actions, cfg.mlp_hidden)
        else:
            encoder = make_encoder(space, cfg.state_dim, cfg.mlp_hidden)
            self.agent = ActorCritic(encoder, cfg.state_dim, n_actions, cfg.head_hidden)
        self.optimizers = {"rl": torch.optim.Adam(self.agent.parameters(), lr=cfg.learning_rate, eps=cfg.adam_eps)}

    @classmethod
    def _saved_config(cls, saved: dict) -> dict:
        # checkpoints from before ``vector_net`` existed used the shared trunk for vector observations too
        return {"vector_net": "shared", **saved}

    @property
    def policy(self) -> ActorCritic:
        return self.agent

    # -- one iteration --------------------------------------------------------------------------------------------
    def _iteration(self, update: int, n_updates: int) -> dict:
        cfg = self.config
        self.optimizers["rl"].param_groups[0]["lr"] = rl_learning_rate(cfg.learning_rate, update, n_updates,
                                                                        cfg.anneal_lr)
        t0 = time.perf_counter()
        rollout = self._collect_rollout()
        self.last_rollout = rollout  # what callbacks (the state graph) may look at after the iteration
        t1 = time.perf_counter()
        advantages, returns = self._advantages(rollout)
        metrics = self._update(rollout, advantages, returns)
        metrics.update({"time/rollout_s": t1 - t0, "time/update_s": time.perf_counter() - t1,
                        "charts/learning_rate": self.optimizers["rl"].param_groups[0]["lr"]})
        return metrics

    @torch.no_grad()
    def _collect_rollout(self) -> dict:
        """Step all envs ``n_steps`` times. Returns tensors shaped ``(T, N, ...)``; ``obs`` has T + 1 frames, the
        last being where the next rollout starts; ``done[t]`` marks frame t + 1 as a new episode's first."""
        cfg, envs = self.config, self.envs
        T, N = cfg.n_steps, cfg.n_envs
        obs = torch.empty((T + 1, N, *envs.single_observation_space.shape),
                          dtype=torch.uint8 if self.pixels else torch.float32)
        actions, logprobs = torch.empty((T, N), dtype=torch.long), torch.empty((T, N))
        rewards, values, done = torch.empty((T, N)), torch.empty((T, N)), torch.empty((T, N), dtype=torch.bool)
        terminated = torch.empty((T, N), dtype=torch.bool)
        env_rewards = torch.empty((T, N))  # as the env gave them; `rewards` gets the truncation bootstrap added
        ground_truth = []  # the world's coordinates of frame t + 1 (kept for the state graph and diagnostics)
        obs[0] = self._next_obs
        for t in range(T):
            logits, value, _ = self.agent(obs[t])
            # a ~ pi(.|s), drawn as torch.distributions.Categorical would, without building one per step (~0.2 ms)
            log_pi = torch.log_softmax(logits, -1)
            action = torch.multinomial(log_pi.exp(), 1, replacement=True).squeeze(1)
            actions[t], values[t] = action, value
            logprobs[t] = log_pi.gather(1, action[:, None]).squeeze(1)
            next_obs, reward, term, trunc, infos = envs.step(action.numpy())
            reward = torch.as_tensor(reward, dtype=torch.float32)
            ended = np.logical_or(term, trunc)
            self._track_episodes(reward, ended)
            env_rewards[t] = reward
            reward = reward.clone()
            cut = np.flatnonzero(trunc & ~term)
            if len(cut):  # time limit: the episode did not end, so bootstrap from its true last observation
                final = torch.as_tensor(np.stack(infos["final_obs"][cut]))
                reward[cut] += cfg.gamma * self.agent.heads(self.agent.encoder(final))[1]
            rewards[t], done[t], terminated[t] = reward, torch.as_tensor(ended), torch.as_tensor(term)
            obs[t + 1] = torch.as_tensor(next_obs)
            if "ground_truth" in infos:
                ground_truth.append(np.asarray(infos["ground_truth"], dtype=np.float32))
        self._next_obs = obs[T].clone()
        last_value = self.agent(obs[T])[1]
        rollout = {"obs": obs, "actions": actions, "logprobs": logprobs, "rewards": rewards, "values": values,
                   "done": done, "terminated": terminated, "last_value": last_value, "env_rewards": env_rewards}
        if len(ground_truth) == T:
            rollout["ground_truth"] = torch.as_tensor(np.stack(ground_truth))  # (T, N, G)
        return rollout

    @staticmethod
    def gae(rewards, values, done, last_value, gamma: float, lam: float):
        """Generalised advantage estimates, ``(T, N)`` each.

        delta_t = r_t + gamma V(o_t+1) (1 - done_t) - V(o_t);  A_t = delta_t + gamma lambda (1 - done_t) A_t+1.
        ``rewards`` already include gamma V(final obs) for truncated steps, so ``done`` may cut every ending.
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

    def _advantages(self, rollout: dict):
        cfg = self.config
        return self.gae(rollout["rewards"], rollout["values"], rollout["done"], rollout["last_value"],
                        cfg.gamma, cfg.gae_lambda)

    def ppo_loss(self, logits, value, actions, old_logprobs, old_values, advantages, returns):
        """The clipped PPO objective on one minibatch; returns ``(loss, metrics)``."""
        cfg = self.config
        logp_all = torch.log_softmax(logits, -1)
        logprobs = logp_all.gather(1, actions[:, None]).squeeze(1)
        entropy = -(logp_all.exp() * logp_all).sum(-1).mean()
        log_ratio = logprobs - old_logprobs
        ratio = log_ratio.exp()
        if cfg.norm_adv:
            advantages = (advantages - advantages.mean()) / (advantages.std() + 1e-8)
        policy_loss = torch.max(-advantages * ratio,
                                -advantages * ratio.clamp(1 - cfg.clip_coef, 1 + cfg.clip_coef)).mean()
        if cfg.clip_value_loss:
            clipped = old_values + (value - old_values).clamp(-cfg.clip_coef, cfg.clip_coef)
            value_loss = 0.5 * torch.max((value - returns) ** 2, (clipped - returns) ** 2).mean()
        else:
            value_loss = 0.5 * ((value - returns) ** 2).mean()
        loss = policy_loss + cfg.vf_coef * value_loss - cfg.ent_coef * entropy
        with torch.no_grad():
            metrics = {"losses/policy_loss": policy_loss.item(), "losses/value_loss": value_loss.item(),
                       "losses/entropy": entropy.item(), "losses/approx_kl": ((ratio - 1) - log_ratio).mean().item(),
                       "losses/clipfrac": ((ratio - 1).abs() > cfg.clip_coef).float().mean().item()}
        return loss, metrics

    def _minibatches(self):
        """Index sets of the minibatches of one epoch, drawn from the seeded torch generator."""
        cfg = self.config
        order = torch.randperm(cfg.batch_size, generator=self.generator)
        return order.view(cfg.n_minibatches, cfg.minibatch_size)

    def _flat_batch(self, rollout: dict, advantages, returns) -> dict:
        """The rollout's per-transition tensors, ``(T, N, ...) -> (T N, ...)``: row ``t N + i`` is env i at step t."""
        flat = lambda x: x.reshape(self.config.batch_size, *x.shape[2:])  # noqa: E731
        return {"obs": flat(rollout["obs"][:-1]), "actions": flat(rollout["actions"]),
                "logprobs": flat(rollout["logprobs"]), "values": flat(rollout["values"]),
                "advantages": flat(advantages), "returns": flat(returns)}

    def _update(self, rollout: dict, advantages, returns) -> dict:
        batch = self._flat_batch(rollout, advantages, returns)
        logs = [self._rl_step(index, batch) for _ in range(self.config.n_epochs) for index in self._minibatches()]
        return self._summarise(logs, batch)

    @staticmethod
    def _summarise(logs: list[dict], batch: dict) -> dict:
        out = {key: float(np.mean([m[key] for m in logs])) for key in logs[0]}
        y, v = batch["returns"].numpy(), batch["values"].numpy()
        out["losses/explained_variance"] = float(1 - np.var(y - v) / np.var(y)) if np.var(y) > 0 else float("nan")
        return out

    def _minibatch_loss(self, logits, value, index, batch):
        return self.ppo_loss(logits, value, batch["actions"][index], batch["logprobs"][index],
                             batch["values"][index], batch["advantages"][index], batch["returns"][index])

    def _rl_step(self, index: torch.Tensor, batch: dict) -> dict:
        """One gradient step of the PPO loss on the rows ``index`` of the flattened rollout."""
        # index_select, not batch["obs"][index]: the same frames, ~10x faster for a (B, 64, 64, 3) uint8 gather
        logits, value, _ = self.agent(batch["obs"].index_select(0, index))
        loss, metrics = self._minibatch_loss(logits, value, index, batch)
        self._check_finite(loss, "PPO loss")
        optimizer = self.optimizers["rl"]
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(self.agent.parameters(), self.config.max_grad_norm)
        optimizer.step()
        return metrics
