"""POAR: PPO whose encoder phi the SRL priors train too, online, on the same minibatches (paper section 3.3).

POAR is ``PPO`` with a different ``optimize``: every minibatch step runs phi once and takes two optimizer steps,

    L_RL  = L_PPO                    (optimizer 1: the policy and value heads, and phi)
    L_SRL = sum_x w_x L_x            (optimizer 2: phi and the prior heads, ``srl.py``)

and on a parameter theta that both share (phi's), optimizer 1 follows alpha * dL_RL/dtheta instead of dL_RL/dtheta
(paper: alpha = 0.001). With alpha = 0 the RL loss does not reach phi at all, which is what the original did in
effect: the representation then learns from the priors alone. Learning rates: lr1 decays linearly (PPO's), lr2
follows ``srl_schedule`` (``schedules.py``).

A minibatch is made of windows of ``srl_window`` consecutive steps of one env, so that each frame goes through phi
once and serves as o_t for PPO and as o_t / o_t+1 for the priors (transitions across an episode reset are masked).
Adam rescales each parameter's gradient by its running RMS, so a constant alpha changes Adam's step far less than
alpha suggests (only through ``adam_eps``); notebook 06 measures it.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
from torch import nn

from .common.checks import check_choice, check_number, check_positive_int
from .common.learner import set_learning_rate
from .demos import load_demos
from .encoder import use_precision
from .ppo import PPO, ActorCritic, PPOConfig, Rollout, mean_metrics, state_heads
from .schedules import SCHEDULE_ALIASES, SRL_SCHEDULES, srl_learning_rate
from .srl import SRLConfig, SRLModel


@dataclass
class POARConfig(SRLConfig, PPOConfig):
    """PPO's settings, the SRL model's (``SRLConfig``) and POAR's own. The layout sets ``state_dim`` (split) or
    reads it (combined)."""

    alpha: float = 1e-3
    """multiplier of the RL gradient on the shared encoder (0: the RL loss does not train the encoder)"""
    srl_learning_rate: float = 5e-4
    """optimizer 2's initial learning rate lr2_0 (the original's 5e-4; the paper prints 2e-4)"""
    srl_schedule: str = "original"
    """"original" (the original's: decays; "code", its old spelling, is accepted), "paper" (the printed formula:
    grows), or "constant"."""
    beta: float = 20.0
    """decay rate of the SRL learning-rate schedule"""
    srl_window: int = 8
    """PPO minibatches are made of windows of this many consecutive transitions, so that the SRL priors can use
    the same frames as sequences (s_t+1 is the next row): each frame is encoded once per step"""
    reconstruct_every: int = 2
    """decode every k-th frame of a minibatch for the reconstruction prior (the decoder is the costliest part of a
    step; 1 decodes all)"""
    demos: str | None = None
    """expert demonstration file (.npz) for a "domain" prior in the layout"""
    domain_samples: int = 256
    """demonstration rows drawn for each SRL step's MMD (the file must hold at least this many)"""
    domain_on: str = "state"
    """what the domain prior pulls towards the experts' coordinates: "state" (the domain slice of s, the paper) or
    "forward" (the forward model's prediction f(s_t, a_t), the original's; the domain item must then share the
    forward slice, e.g. "forward:1:10 domain:1:-1")"""

    def __post_init__(self):
        super().__post_init__()  # SRLConfig's (the layout sets state_dim), then PPOConfig's
        check_number("POARConfig.alpha", self.alpha, 0)
        self.srl_schedule = SCHEDULE_ALIASES.get(self.srl_schedule, self.srl_schedule)
        check_choice("POARConfig.srl_schedule", self.srl_schedule, SRL_SCHEDULES)
        check_number("POARConfig.srl_learning_rate", self.srl_learning_rate, 0, low_open=True)
        for name in ("srl_window", "domain_samples", "reconstruct_every"):
            check_positive_int(f"POARConfig.{name}", getattr(self, name))
        if self.srl_window >= self.n_steps:
            raise ValueError(f"POARConfig.srl_window={self.srl_window} must be < n_steps={self.n_steps}")
        if self.n_steps % self.srl_window or (self.n_envs * self.n_steps // self.srl_window) % self.n_minibatches:
            raise ValueError(f"POARConfig.srl_window={self.srl_window} must divide n_steps={self.n_steps}, and the "
                             f"resulting n_envs * n_steps / srl_window windows must split into "
                             f"n_minibatches={self.n_minibatches} equal groups")
        if "domain" in self.state_layout() and self.demos is None:
            raise ValueError("the layout has a 'domain' prior: POARConfig.demos must name a demonstration file")
        check_choice("POARConfig.domain_on", self.domain_on, ("state", "forward"))


def domain_targets(cfg: POARConfig, srl: SRLModel) -> torch.Tensor:
    """The experts' robot coordinates ``(K, dim)`` for the domain prior, checked against the layout and config."""
    demos = load_demos(cfg.demos, min_rows=cfg.domain_samples)
    coords = demos.robot_positions.shape[1]
    width = srl.layout.slices["domain"].stop - srl.layout.slices["domain"].start
    if cfg.domain_on == "state" and width != coords:
        raise ValueError(f"POARConfig.demos {cfg.demos}: robot positions have {coords} dims but the layout's domain "
                         f"slice has {width}; make its dim {coords}")
    if cfg.domain_on == "forward" and width < coords:
        raise ValueError(f"POARConfig.demos {cfg.demos}: robot positions have {coords} dims but the forward slice "
                         f"that domain_on='forward' pulls has only {width}")
    return torch.as_tensor(demos.robot_positions)


def window_minibatches(n_envs: int, n_steps: int, window: int, n_minibatches: int, generator: torch.Generator):
    """One epoch's minibatches of windows: each env's rollout cut into windows of ``window`` steps, the windows
    shuffled and dealt into ``n_minibatches`` groups. Yields ``(env (n,), start (n,))`` index tensors."""
    env = torch.arange(n_envs).repeat_interleave(n_steps // window)
    start = torch.arange(0, n_steps, window).repeat(n_envs)
    order = torch.randperm(len(env), generator=generator)
    for group in order.view(n_minibatches, -1):
        yield env[group], start[group]


def poar_step(rl_loss: torch.Tensor, srl_loss: torch.Tensor, rl_optimizer: torch.optim.Optimizer,
              srl_optimizer: torch.optim.Optimizer, shared: list[nn.Parameter], alpha: float,
              max_grad_norm: float) -> None:
    """One step of each optimizer (paper section 3.3, the gradient rule for theta in Theta_SRL and Theta_RL).

    Optimizer 1 steps on dL_RL, with alpha dL_RL/dtheta on the ``shared`` parameters, its gradient norm clipped at
    ``max_grad_norm``; optimizer 2 steps on dL_SRL. Each optimizer sees only its own loss's gradient on phi.
    With alpha = 0 optimizer 1 must not hold the shared parameters (L_RL then stops at a detached state).
    """
    rl_optimizer.zero_grad(set_to_none=True)
    srl_optimizer.zero_grad(set_to_none=True)
    rl_params = [p for group in rl_optimizer.param_groups for p in group["params"]]
    if alpha == 0:  # the two losses touch disjoint parameters: one backward pass serves both
        (rl_loss + srl_loss).backward()
        nn.utils.clip_grad_norm_(rl_params, max_grad_norm)
        rl_optimizer.step()
        srl_optimizer.step()
        return
    rl_loss.backward(retain_graph=True)
    rl_grads = [p.grad for p in shared]
    for p in shared:
        p.grad = None
    srl_loss.backward()
    srl_grads = [p.grad for p in shared]
    for p, grad in zip(shared, rl_grads):
        p.grad = None if grad is None else alpha * grad
    nn.utils.clip_grad_norm_(rl_params, max_grad_norm)
    rl_optimizer.step()
    for p, grad in zip(shared, srl_grads):
        p.grad = grad
    srl_optimizer.step()


class POAR(PPO):
    """PPO and the SRL priors trained together on one encoder; ``POAR(env_id, POARConfig(...)).learn(steps)``."""

    algorithm = "poar"
    config_class = POARConfig

    def build(self):
        """The SRL model (phi, psi, the priors), PPO's heads on its phi, and the two optimizers."""
        cfg = self.config
        self.srl = SRLModel.from_config(self.envs.single_observation_space, self.envs.single_action_space, cfg,
                                        cfg.domain_on)
        self.agent = ActorCritic(self.srl.encoder, *state_heads(cfg.state_dim, self.envs.single_action_space.n,
                                                                cfg.head_hidden))
        use_precision(self.srl, cfg.precision)
        self.shared = list(self.srl.encoder.parameters())
        heads = [p for p in self.agent.parameters() if all(p is not q for q in self.shared)]
        self.optimizers = {  # with alpha = 0 the encoder is not optimizer 1's business at all
            "rl": torch.optim.Adam(heads + (self.shared if cfg.alpha > 0 else []), lr=cfg.learning_rate,
                                   eps=cfg.adam_eps),
            "srl": torch.optim.Adam(self.srl.parameters(), lr=cfg.srl_learning_rate, eps=cfg.adam_eps),
        }
        self.modules = {"policy": self.agent, "srl": self.srl}
        # the experts' coordinates, read and checked now rather than at the first training step
        self.domain_positions = domain_targets(cfg, self.srl) if "domain" in self.srl.layout else None

    def joint_step(self, rl_loss: torch.Tensor, srl_loss: torch.Tensor) -> None:
        """One step of both optimizers on a minibatch's two losses (``poar_step``; override to use your own)."""
        cfg = self.config
        poar_step(rl_loss, srl_loss, self.optimizers["rl"], self.optimizers["srl"], self.shared, cfg.alpha,
                  cfg.max_grad_norm)

    def optimize(self, rollout: Rollout, advantages, returns, update: int, n_updates: int) -> dict:
        """POAR's minibatch epochs: per minibatch one pass of phi, then L_RL and L_SRL, then ``poar_step``."""
        cfg, (T, N) = self.config, rollout.actions.shape
        lr1 = self.optimizers["rl"].param_groups[0]["lr"]  # PPO's linear decay, set by ``iteration``
        lr2 = srl_learning_rate(cfg.srl_schedule, cfg.srl_learning_rate, update, n_updates, cfg.beta, lr1)
        set_learning_rate(self.optimizers["srl"], lr2)
        # the batch without its frames: those come from the windows below, gathered and moved per minibatch
        batch = {name: rows.to(self.device) for name, rows in rollout.flat(advantages, returns).items()
                 if name != "obs"}
        obs_shape, width = rollout.obs.shape[2:], cfg.srl_window
        all_frames = rollout.obs.reshape(-1, *obs_shape)  # (T + 1) N frames; row t N + i is env i's frame t
        batch["obs"] = all_frames  # on the CPU; its first T N rows are the flat batch's frames, in the same order
        logs = []
        for _ in range(cfg.n_epochs):
            for env, start in window_minibatches(N, T, width, cfg.n_minibatches, self.generator):
                steps = start[:, None] + torch.arange(width + 1)  # (n, W + 1): each window's frame indices
                rows = steps * N + env[:, None]  # their rows in all_frames
                frames = all_frames.index_select(0, rows.reshape(-1)).to(self.device)  # (n (W + 1), *obs_shape)
                states = self.srl.encoder(frames).view(len(env), width + 1, -1)  # the one pass of phi
                # L_RL on each window's first W frames: s_t -> pi, V (detached with alpha = 0)
                rl_states = states[:, :-1].reshape(len(env) * width, -1)
                logits, value = self.agent.heads(rl_states.detach() if cfg.alpha == 0 else rl_states)
                rl_loss, metrics = self.loss(logits, value, batch, rows[:, :-1].reshape(-1))
                self.check_finite(rl_loss, "PPO loss")
                # L_SRL on the windows as sequences of W + 1 frames: s_t+1 is the next row of states
                pick = lambda x: x[steps[:, :-1], env[:, None]]  # noqa: E731  (T, N) -> (n, W)
                drawn = (None if self.domain_positions is None else self.domain_positions[
                    torch.randint(len(self.domain_positions), (cfg.domain_samples,), generator=self.generator)])
                srl_loss, losses = self.srl.loss_on_states(
                    states, frames.view(len(env), width + 1, *obs_shape), pick(rollout.actions),
                    pick(rollout.env_rewards), ~pick(rollout.done), drawn, reconstruct_every=cfg.reconstruct_every)
                self.check_finite(srl_loss, "SRL loss")
                self.joint_step(rl_loss, srl_loss)
                self.srl.after_step()
                metrics["srl/total"] = srl_loss.item()
                metrics.update({f"srl/{name}": loss.item() for name, loss in losses.items()})
                logs.append(metrics)
        return {**mean_metrics(logs, batch), "charts/srl_learning_rate": lr2}
