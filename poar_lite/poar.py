"""POAR: PPO whose encoder is also trained, online, by the SRL priors (paper section 3).

One encoder phi is shared by PPO's heads and by the SRL model's priors. Each PPO minibatch step is followed by an SRL
step on consecutive frames of the same rollout, with its own optimizer:

* optimizer 1 minimises L_RL = L_PPO over the heads and phi, but on phi (the shared parameters) the RL gradient is
  multiplied by ``alpha`` (paper: 0.001). With ``alpha = 0`` the RL loss does not reach phi at all, which is what the
  original code did in effect: the representation then learns from the priors alone;
* optimizer 2 minimises L_SRL = sum_x w_x L_x over phi and the prior heads (``srl.py``), transitions across an
  episode reset masked out.

Both optimizers step on the same minibatch: windows of ``srl_window`` consecutive steps of one env, so that every
frame goes through phi once and serves as o_t for PPO and as o_t / o_t+1 for the priors. (Plain PPO draws its
minibatches as independent transitions; windows are what recurrent PPO implementations use, and cost nothing here.)

Note that Adam rescales each parameter's gradient by its running RMS, so multiplying a gradient by a constant alpha
changes Adam's step far less than alpha suggests (only through ``adam_eps``); notebook 06 measures this.

Learning rates: optimizer 1 follows PPO's linear decay; optimizer 2 follows ``srl_schedule`` (``schedules.py``).
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn

from .demos import load_demos
from .ppo import PPO, ActorCritic, PPOConfig
from .schedules import SRL_SCHEDULES, rl_learning_rate, srl_learning_rate
from .srl import SRLModel, StateLayout

DEFAULT_LAYOUT = "autoencoder:1:200 reward:5:-1 inverse:2:20 forward:1:10"


@dataclass
class POARConfig(PPOConfig):
    """PPO's settings plus the SRL model's. ``state_dim`` is set from the layout (split) or read by it (combined)."""

    layout: str = DEFAULT_LAYOUT
    """priors as name:weight:dim items (the original command line's form; -1 shares the previous slice)"""
    mode: str = "split"
    """"split": each prior its own slice of s; "combined": every prior on all of s (then state_dim sets the width)"""
    alpha: float = 1e-3
    """multiplier of the RL gradient on the shared encoder (0: the RL loss does not train the encoder)"""
    srl_learning_rate: float = 5e-4
    """optimizer 2's initial learning rate lr2_0 (original code 5e-4; the paper prints 2e-4)"""
    srl_schedule: str = "code"
    """"code" (decays, the original default), "paper" (the printed formula: grows), or "constant\""""
    beta: float = 20.0
    """decay rate of the SRL learning-rate schedule"""
    srl_window: int = 8
    """PPO minibatches are made of windows of this many consecutive transitions, so that the SRL priors can use
    the same frames as sequences (s_t+1 is the next row): each frame is encoded once per step"""
    reconstruct_every: int = 2
    """decode every k-th frame of a minibatch for the reconstruction prior (the decoder is the costliest part of a
    step; 1 decodes all)"""
    inverse_loss: str | None = None
    """inverse model loss: None (cross-entropy) or "original" (MSE on softmax, as the original code)"""
    reward_loss: str = "sign"
    """reward model loss: "sign" (3 classes -1/0/+1), "regression", or "original" (10-class, merges -1 and 0)"""
    demos: str | None = None
    """expert demonstration file (.npz) for a "domain" prior in the layout"""
    domain_samples: int = 256
    """demonstration rows drawn for each SRL step's MMD (the file must hold at least this many)"""
    domain_on: str = "state"
    """what the domain prior pulls towards the experts' coordinates: "state" (the domain slice of s, the paper) or
    "forward" (the forward model's prediction f(s_t, a_t), the original code; the domain item must then share the
    forward slice, e.g. "forward:1:10 domain:1:-1")"""

    def __post_init__(self):
        layout = StateLayout.parse(self.layout, self.mode, self.state_dim if self.mode == "combined" else None)
        self.state_dim = layout.state_dim
        super().__post_init__()
        if not self.alpha >= 0:
            raise ValueError(f"POARConfig.alpha must be >= 0, got {self.alpha!r}")
        if self.srl_schedule not in SRL_SCHEDULES:
            raise ValueError(f"POARConfig.srl_schedule={self.srl_schedule!r}; choose one of {SRL_SCHEDULES}")
        if not self.srl_learning_rate > 0:
            raise ValueError(f"POARConfig.srl_learning_rate must be > 0, got {self.srl_learning_rate!r}")
        for name in ("srl_window", "domain_samples", "reconstruct_every"):
            if not (isinstance(getattr(self, name), int) and getattr(self, name) >= 1):
                raise ValueError(f"POARConfig.{name} must be a positive int, got {getattr(self, name)!r}")
        if self.srl_window >= self.n_steps:
            raise ValueError(f"POARConfig.srl_window={self.srl_window} must be < n_steps={self.n_steps}")
        if self.n_steps % self.srl_window or (self.n_envs * self.n_steps // self.srl_window) % self.n_minibatches:
            raise ValueError(f"POARConfig.srl_window={self.srl_window} must divide n_steps={self.n_steps}, and the "
                             f"resulting n_envs * n_steps / srl_window windows must split into "
                             f"n_minibatches={self.n_minibatches} equal groups")
        if "domain" in layout and self.demos is None:
            raise ValueError("the layout has a 'domain' prior: POARConfig.demos must name a demonstration file")
        if self.domain_on not in ("state", "forward"):
            raise ValueError(f"POARConfig.domain_on={self.domain_on!r}; choose 'state' or 'forward'")


def make_srl_model(envs, cfg) -> SRLModel:
    """The SRL model a POAR or decoupled config describes, for a vector env's spaces."""
    return SRLModel(envs.single_observation_space, envs.single_action_space,
                    StateLayout.parse(cfg.layout, cfg.mode, cfg.state_dim),
                    inverse_loss=cfg.inverse_loss, reward_loss=cfg.reward_loss, mlp_hidden=cfg.mlp_hidden,
                    domain_on=getattr(cfg, "domain_on", "state"))


def domain_targets(cfg, layout: StateLayout) -> torch.Tensor:
    """The experts' robot coordinates ``(N, dim)`` for the domain prior, checked against the layout and config."""
    demos = load_demos(cfg.demos, min_rows=cfg.domain_samples)
    coords = demos.robot_positions.shape[1]
    width = layout.slices["domain"].stop - layout.slices["domain"].start
    if cfg.domain_on == "state" and width != coords:
        raise ValueError(f"POARConfig.demos {cfg.demos}: robot positions have {coords} dims but the layout's domain "
                         f"slice has {width}; make its dim {coords}")
    if cfg.domain_on == "forward" and width < coords:
        raise ValueError(f"POARConfig.demos {cfg.demos}: robot positions have {coords} dims but the forward slice "
                         f"that domain_on='forward' pulls has only {width}")
    return torch.as_tensor(demos.robot_positions)


class POAR(PPO):
    algorithm = "poar"
    config_class = POARConfig

    def _build(self):
        cfg = self.config
        self.srl = make_srl_model(self.envs, cfg)
        self.agent = ActorCritic(self.srl.encoder, cfg.state_dim, self.envs.single_action_space.n, cfg.head_hidden)
        self.shared = list(self.srl.encoder.parameters())
        shared_ids = {id(p) for p in self.shared}
        heads = [p for p in self.agent.parameters() if id(p) not in shared_ids]
        # with alpha = 0 the encoder is not optimizer 1's business at all
        rl_params = heads + (self.shared if cfg.alpha > 0 else [])
        self.optimizers = {
            "rl": torch.optim.Adam(rl_params, lr=cfg.learning_rate, eps=cfg.adam_eps),
            "srl": torch.optim.Adam(self.srl.parameters(), lr=cfg.srl_learning_rate, eps=cfg.adam_eps),
        }
        self.domain_positions = None
        if "domain" in self.srl.layout:  # checked here, before any training step
            self.domain_positions = domain_targets(cfg, self.srl.layout)

    def _modules(self) -> dict[str, nn.Module]:
        return {"policy": self.agent, "srl": self.srl}

    # -- the joint update --------------------------------------------------------------------------------------------
    def _iteration(self, update: int, n_updates: int) -> dict:
        cfg = self.config
        lr1 = rl_learning_rate(cfg.learning_rate, update, n_updates, cfg.anneal_lr)
        lr2 = srl_learning_rate(cfg.srl_schedule, cfg.srl_learning_rate, update, n_updates, cfg.beta, lr1)
        self.optimizers["srl"].param_groups[0]["lr"] = lr2
        metrics = super()._iteration(update, n_updates)
        metrics["charts/srl_learning_rate"] = lr2
        return metrics

    def _window_minibatches(self):
        """One epoch's minibatches of windows: every env's rollout is cut into windows of ``srl_window`` steps,
        the windows shuffled and dealt into ``n_minibatches`` groups. Yields ``(env, start)`` index pairs."""
        cfg = self.config
        width = cfg.srl_window
        env = torch.arange(cfg.n_envs).repeat_interleave(cfg.n_steps // width)
        start = torch.arange(0, cfg.n_steps, width).repeat(cfg.n_envs)
        order = torch.randperm(len(env), generator=self.generator)
        for group in order.view(cfg.n_minibatches, -1):
            yield env[group], start[group]

    def _update(self, rollout: dict, advantages, returns) -> dict:
        batch = self._flat_batch(rollout, advantages, returns)
        logs = [self._joint_step(env, start, batch, rollout)
                for _ in range(self.config.n_epochs) for env, start in self._window_minibatches()]
        return self._summarise(logs, batch)

    def _joint_step(self, env, start, batch: dict, rollout: dict) -> dict:
        """One step of each optimizer on the same windows; every frame goes through phi once.

        The PPO minibatch is the windows' transitions; the SRL model sees the same windows as sequences, where
        s_t+1 is simply the next row of states.
        """
        cfg = self.config
        width, obs_shape = cfg.srl_window, rollout["obs"].shape[2:]
        steps = start[:, None] + torch.arange(width + 1)  # (n, W + 1) frame indices
        rows = steps * cfg.n_envs + env[:, None]  # (n, W + 1): those frames' rows in the flattened (T + 1) N frames
        # index_select on the flattened frames, not rollout["obs"][steps, env[:, None]]: the same frames, ~10x
        # faster than advanced indexing on uint8 pictures
        flat_frames = rollout["obs"].reshape(-1, *obs_shape).index_select(0, rows.reshape(-1))
        frames = flat_frames.view(len(env), width + 1, *obs_shape)
        transitions = steps[:, :-1]
        index = rows[:, :-1].reshape(-1)  # the transitions' rows of the flattened batch (same layout, T N rows)
        states = self.srl.encoder(flat_frames).view(len(env), width + 1, -1)

        rl_state = states[:, :-1].reshape(len(index), -1)
        if cfg.alpha == 0:
            rl_state = rl_state.detach()  # the RL loss trains the heads only
        logits, value = self.agent.heads(rl_state)
        rl_loss, metrics = self._minibatch_loss(logits, value, index, batch)
        self._check_finite(rl_loss, "PPO loss")

        pick = lambda x: x[transitions, env[:, None]]  # noqa: E731  (T, N) -> (n, W)
        domain = None
        if self.domain_positions is not None:
            drawn = torch.randint(len(self.domain_positions), (cfg.domain_samples,), generator=self.generator)
            domain = self.domain_positions[drawn]
        srl_loss, losses = self.srl.loss_on_states(states, frames, pick(rollout["actions"]),
                                                   pick(rollout["env_rewards"]), ~pick(rollout["done"]), domain,
                                                   reconstruct_every=cfg.reconstruct_every)
        self._check_finite(srl_loss, "SRL loss")

        self._step_optimizers(rl_loss, srl_loss)
        metrics["srl/total"] = srl_loss.item()
        metrics.update({f"srl/{name}": loss.item() for name, loss in losses.items()})
        return metrics

    def _step_optimizers(self, rl_loss: torch.Tensor, srl_loss: torch.Tensor) -> None:
        """Optimizer 1 on L_RL (alpha times its gradient on the shared phi), optimizer 2 on L_SRL."""
        rl_opt, srl_opt = self.optimizers["rl"], self.optimizers["srl"]
        rl_opt.zero_grad(set_to_none=True)
        srl_opt.zero_grad(set_to_none=True)
        rl_params = [p for group in rl_opt.param_groups for p in group["params"]]
        if self.config.alpha == 0:
            # the two losses touch disjoint parameters (L_RL stops at the detached state): one backward serves both
            (rl_loss + srl_loss).backward()
            nn.utils.clip_grad_norm_(rl_params, self.config.max_grad_norm)
            rl_opt.step()
            srl_opt.step()
            return
        rl_loss.backward(retain_graph=True)
        rl_grads = [p.grad for p in self.shared]
        for p in self.shared:
            p.grad = None
        srl_loss.backward()
        srl_grads = [p.grad for p in self.shared]
        for p, grad in zip(self.shared, rl_grads):
            p.grad = None if grad is None else self.config.alpha * grad
        nn.utils.clip_grad_norm_(rl_params, self.config.max_grad_norm)
        rl_opt.step()
        for p, grad in zip(self.shared, srl_grads):
            p.grad = grad
        srl_opt.step()
