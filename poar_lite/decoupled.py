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

from .common.checks import check_positive_int
from .encoder import use_precision
from .ppo import PPO, ActorCritic, PPOConfig, state_heads
from .srl import SRLConfig, SRLModel
from .srl_training import collect_random_transitions, train_srl


@dataclass
class DecoupledConfig(SRLConfig, PPOConfig):
    """PPO's settings, the SRL model's (``SRLConfig``) and the offline SRL stage's."""

    pretrain_episodes: int = 250
    """random-policy episodes collected for the SRL stage"""
    pretrain_steps: int = 3000
    """SRL gradient steps"""
    pretrain_batch_size: int = 256
    """transitions per SRL step"""
    pretrain_learning_rate: float = 5e-4
    """Adam step size of the SRL stage"""
    pretrain_reconstruct_every: int = 1
    """decode every k-th frame of an SRL batch (POAR's ``reconstruct_every``; the decoder is most of the stage's
    time, and 2 keeps the loss an unbiased estimate of the same one; 1, the original's, decodes all)"""
    normalize_states: bool = False
    """standardise each coordinate of the frozen state by its mean and std over the pretraining frames, clipped at
    +-10, before PPO's heads (S-RL Toolbox, whose baseline this is, normalises SRL states for RL, with a running
    mean and std). False: the raw state, as the paper tier's runs have it"""

    def __post_init__(self):
        super().__post_init__()  # SRLConfig's (the layout sets state_dim), then PPOConfig's
        if "domain" in self.state_layout():
            raise ValueError("DecoupledConfig.layout: the domain prior is only wired into POAR")
        for name in ("pretrain_episodes", "pretrain_steps", "pretrain_batch_size", "pretrain_reconstruct_every"):
            check_positive_int(f"DecoupledConfig.{name}", getattr(self, name))


#: how far a standardised state coordinate may go (VecNormalize's default clip, which S-RL Toolbox used)
STATE_CLIP = 10.0
#: every k-th pretraining frame serves the states' mean and std: neighbouring frames are nearly alike
STATISTICS_STRIDE = 5


class FrozenEncoder(torch.nn.Module):
    """phi without gradients: ``(B, *obs_shape) -> (B, D)``, computed under ``no_grad``.

    With ``state_dim`` given, the states are standardised, ``clip((s - mean) / std, -10, 10)``, by the statistics
    that ``set_statistics`` stores (buffers, so a checkpoint keeps them); until then mean 0 and std 1.
    """

    def __init__(self, encoder: torch.nn.Module, state_dim: int | None = None):
        super().__init__()
        self.encoder = encoder.requires_grad_(False)
        self.normalize = state_dim is not None
        if self.normalize:
            self.register_buffer("state_mean", torch.zeros(state_dim))
            self.register_buffer("state_std", torch.ones(state_dim))

    @torch.no_grad()
    def set_statistics(self, states: torch.Tensor) -> None:
        """Store the mean and std ``(D,)`` of ``states`` ``(N, D)`` (std floored at 1e-4: a constant coordinate
        must not blow up)."""
        states = torch.as_tensor(states, dtype=torch.float32)
        self.state_mean.copy_(states.mean(0))
        self.state_std.copy_(states.std(0).clamp_min(1e-4))

    def forward(self, obs):
        with torch.no_grad():
            states = self.encoder(obs)
            if self.normalize:
                states = ((states - self.state_mean) / self.state_std).clamp(-STATE_CLIP, STATE_CLIP)
            return states


class Decoupled(PPO):
    """``Decoupled(env_id, DecoupledConfig(...)).learn(steps)`` pretrains the SRL model first, then runs PPO."""

    algorithm = "decoupled"
    config_class = DecoupledConfig

    def build(self):
        """The SRL model, PPO's heads on its frozen phi, and an optimizer for the heads alone."""
        cfg = self.config
        self.srl = SRLModel.from_config(self.envs.single_observation_space, self.envs.single_action_space, cfg)
        self.agent = ActorCritic(FrozenEncoder(self.srl.encoder, cfg.state_dim if cfg.normalize_states else None),
                                 *state_heads(cfg.state_dim, self.envs.single_action_space.n, cfg.head_hidden))
        use_precision(self.srl, cfg.precision)
        heads = list(self.agent.policy_head.parameters()) + list(self.agent.value_head.parameters())
        self.optimizers = {"rl": torch.optim.Adam(heads, lr=cfg.learning_rate, eps=cfg.adam_eps)}
        self.modules = {"policy": self.agent, "srl": self.srl}
        self.pretrained = False
        self.pretrain_history: dict = {}

    def pretrain(self, progress_bar: bool = False) -> dict:
        """The SRL stage: random frames, then ``train_srl``; returns the per-prior loss history."""
        cfg = self.config
        episode_steps = self.env_kwargs.get("max_episode_steps") or gym.spec(self.env_id).max_episode_steps or 250
        data = collect_random_transitions(self.env_id, cfg.pretrain_episodes * episode_steps, seed=cfg.seed,
                                          **cfg.env_kwargs)
        self.srl.encoder.requires_grad_(True)
        history = train_srl(self.srl, data, steps=cfg.pretrain_steps, batch_size=cfg.pretrain_batch_size,
                            lr=cfg.pretrain_learning_rate, seed=cfg.seed, progress_bar=progress_bar,
                            reconstruct_every=cfg.pretrain_reconstruct_every)
        self.srl.encoder.requires_grad_(False)
        if cfg.normalize_states:
            self.agent.encoder.set_statistics(self.srl.predict_states(data.obs[::STATISTICS_STRIDE]))
        self.pretrained = True
        self.pretrain_history = {name: [float(v) for v in values] for name, values in history.items()}
        return self.pretrain_history

    def learn(self, total_timesteps: int, callback=None, progress_bar: bool = False):
        """``pretrain`` (once), then PPO on the frozen states."""
        check_positive_int("total_timesteps", total_timesteps)
        if not self.pretrained:
            self.pretrain(progress_bar)
        return super().learn(total_timesteps, callback, progress_bar)

    def extra_state(self) -> dict:
        return {"pretrained": self.pretrained, "pretrain_history": self.pretrain_history}

    def load_extra_state(self, state: dict) -> None:
        self.pretrained = bool(state["pretrained"])
        self.pretrain_history = dict(state["pretrain_history"])
