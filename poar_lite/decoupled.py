"""The decoupled baseline (Raffin et al. 2019): learn the state first, then the policy on a frozen encoder.

1. collect ``pretrain_episodes`` episodes with a uniform random policy (the original used 250);
2. fit the SRL model on them offline (``srl_training.train_srl``), with the same layouts as POAR;
3. freeze the encoder phi and run PPO on its states: only the policy and value heads learn.

Its weakness is what POAR addresses: frames from a random policy rarely show what a good policy sees (a robot
sitting on its target, for one), and the frozen phi cannot adapt once the policy starts to go there.
"""
from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import torch

from .poar import DEFAULT_LAYOUT, make_srl_model
from .ppo import PPO, ActorCritic, PPOConfig
from .srl import StateLayout
from .srl_training import collect_random_transitions, train_srl


@dataclass
class DecoupledConfig(PPOConfig):
    """PPO's settings plus the offline SRL stage."""

    layout: str = DEFAULT_LAYOUT
    """priors as name:weight:dim items, as in POARConfig"""
    mode: str = "split"
    """"split" or "combined", as in POARConfig"""
    pretrain_episodes: int = 250
    """random-policy episodes collected for the SRL stage"""
    pretrain_steps: int = 3000
    """SRL gradient steps"""
    pretrain_batch_size: int = 256
    """transitions per SRL step"""
    pretrain_learning_rate: float = 5e-4
    """Adam step size of the SRL stage"""
    inverse_loss: str | None = None
    """as in POARConfig"""
    reward_loss: str = "sign"
    """as in POARConfig"""

    def __post_init__(self):
        layout = StateLayout.parse(self.layout, self.mode, self.state_dim if self.mode == "combined" else None)
        if "domain" in layout:
            raise ValueError("DecoupledConfig.layout: the domain prior is only wired into POAR")
        self.state_dim = layout.state_dim
        super().__post_init__()
        for name in ("pretrain_episodes", "pretrain_steps", "pretrain_batch_size"):
            if not (isinstance(getattr(self, name), int) and getattr(self, name) >= 1):
                raise ValueError(f"DecoupledConfig.{name} must be a positive int, got {getattr(self, name)!r}")


class FrozenEncoder(torch.nn.Module):
    """phi without gradients: ``(B, *obs_shape) -> (B, D)``, computed under ``no_grad``."""

    def __init__(self, encoder: torch.nn.Module):
        super().__init__()
        self.encoder = encoder.requires_grad_(False)

    def forward(self, obs):
        with torch.no_grad():
            return self.encoder(obs)


class Decoupled(PPO):
    algorithm = "decoupled"
    config_class = DecoupledConfig

    def _build(self):
        cfg = self.config
        self.srl = make_srl_model(self.envs, cfg)
        self.agent = ActorCritic(FrozenEncoder(self.srl.encoder), cfg.state_dim, self.envs.single_action_space.n,
                                 cfg.head_hidden)
        heads = list(self.agent.policy_head.parameters()) + list(self.agent.value_head.parameters())
        self.optimizers = {"rl": torch.optim.Adam(heads, lr=cfg.learning_rate, eps=cfg.adam_eps)}
        self.pretrained = False
        self.pretrain_history: dict = {}

    def _modules(self):
        return {"policy": self.agent, "srl": self.srl}

    def pretrain(self, progress_bar: bool = False) -> dict:
        """The SRL stage: random frames, then ``train_srl``; returns the per-prior loss history."""
        cfg = self.config
        data = collect_random_transitions(self.env_id, cfg.pretrain_episodes * (gym.spec(self.env_id).max_episode_steps or 250),
                                          seed=cfg.seed, **cfg.env_kwargs)
        self.srl.encoder.requires_grad_(True)
        history = train_srl(self.srl, data, steps=cfg.pretrain_steps, batch_size=cfg.pretrain_batch_size,
                            lr=cfg.pretrain_learning_rate, seed=cfg.seed, progress_bar=progress_bar)
        self.srl.encoder.requires_grad_(False)
        self.pretrained = True
        self.pretrain_history = {name: [float(v) for v in values] for name, values in history.items()}
        return self.pretrain_history

    def _before_learning(self, progress_bar: bool) -> None:
        if not self.pretrained:
            self.pretrain(progress_bar)

    def _extra_state(self) -> dict:
        return {"pretrained": self.pretrained, "pretrain_history": self.pretrain_history}

    def _restore_extra(self, state: dict) -> None:
        self.pretrained = bool(state["pretrained"])
        self.pretrain_history = dict(state["pretrain_history"])
