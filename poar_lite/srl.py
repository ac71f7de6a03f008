"""The SRL model: one encoder phi, the priors of a state layout on its state, and L_SRL = sum_x w_x L_x.

``layout.py`` says which prior sees which slice of s. With ``domain_on="forward"`` (the original's choice) the
domain prior's MMD is taken on the forward model's prediction f(s_t, a_t) instead of the state, its first
coordinates, for the transitions that do not cross a reset; the domain item then shares the forward slice
(``forward:1:10 domain:1:-1``).

``SRLConfig`` holds the SRL model's settings that POAR and the decoupled baseline share.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import gymnasium as gym
import numpy as np
import torch
from torch import nn

from .autoencoder import make_decoder, reconstruction_loss
from .common.checks import check_choice
from .encoder import make_encoder
from .forward import ForwardModel
from .inverse import INVERSE_LOSSES, InverseModel
from .layout import DEFAULT_LAYOUT, PriorSpec, StateLayout
from .mmd import DEFAULT_BANDWIDTHS, mmd2
from .reward import REWARD_LOSSES, RewardModel
from .self_predictive import TARGETS as SELF_PREDICTIVE_TARGETS, SelfPredictiveModel

#: what the domain prior pulls towards the experts' coordinates: the encoder's state (paper) or f(s_t, a_t) (original)
DOMAIN_TARGETS = ("state", "forward")


@dataclass
class SRLConfig:
    """The SRL model's settings, added to PPO's by ``POARConfig`` and ``DecoupledConfig`` (a config mixin: the
    class it is mixed into provides ``state_dim``, which the layout sets in split mode and reads in combined mode)."""

    layout: str = DEFAULT_LAYOUT
    """priors as name:weight:dim items (the original command line's form; -1 shares the previous slice)"""
    mode: str = "split"
    """"split": each prior its own slice of s; "combined": every prior on all of s (then state_dim sets the width)"""
    inverse_loss: str | None = None
    """inverse model loss: None (cross-entropy for discrete actions) or "original" (MSE on softmax, as the original)"""
    reward_loss: str = "sign"
    """reward model loss: "sign" (3 classes -1/0/+1), "mse" (regression), or "original" (10-class, merges -1 and 0)"""
    spr_horizon: int = 5
    """the self-predictive prior's K, steps predicted ahead (at most the window its frames come in)"""
    spr_tau: float = 0.99
    """the self-predictive prior's moving-average rate for its target encoder (0: a fresh copy at every step)"""
    spr_target: str = "ema"
    """the self-predictive prior's targets: "ema" (a moving average of phi, no gradient) or "online" (phi itself,
    with gradients: the version that collapses)"""

    def __post_init__(self):
        name = type(self).__name__
        layout = StateLayout.parse(self.layout, self.mode, self.state_dim if self.mode == "combined" else None)
        self.state_dim = layout.state_dim
        if self.inverse_loss is not None:
            check_choice(f"{name}.inverse_loss", self.inverse_loss, INVERSE_LOSSES)
        check_choice(f"{name}.reward_loss", self.reward_loss, REWARD_LOSSES)
        check_choice(f"{name}.spr_target", self.spr_target, SELF_PREDICTIVE_TARGETS)
        if isinstance(self.spr_horizon, bool) or not isinstance(self.spr_horizon, int) or self.spr_horizon < 1:
            raise ValueError(f"{name}.spr_horizon must be a positive int, got {self.spr_horizon!r}")
        if not (isinstance(self.spr_tau, (int, float)) and 0 <= self.spr_tau < 1):
            raise ValueError(f"{name}.spr_tau must be a number in [0, 1), got {self.spr_tau!r}")
        super().__post_init__()

    def state_layout(self) -> StateLayout:
        return StateLayout.parse(self.layout, self.mode, self.state_dim)


class SRLModel(nn.Module):
    """The encoder phi and the priors of a layout, with ``loss`` -> (L_SRL, {name: L_x}).

    ``layout``: a ``StateLayout``, a ``name:weight:dim`` string or a list of ``PriorSpec`` (then ``mode`` and
    ``state_dim`` build the layout). ``inverse_loss`` / ``reward_loss``: see ``inverse.py`` / ``reward.py``.
    ``head_hidden``: hidden widths per prior head, e.g. ``{"forward": (64,)}``, overriding the heads' defaults
    (forward and inverse linear, reward one layer of 64). ``mlp_hidden``: the MLP encoder / decoder for vectors.
    ``spr``: the self-predictive prior's ``horizon``, ``tau`` and ``target`` (``self_predictive.py``); with that
    prior, call ``after_step`` after every optimizer step, which moves its target encoder.
    """

    def __init__(self, observation_space: gym.Space, action_space: gym.Space,
                 layout: StateLayout | str | Sequence[PriorSpec], state_dim: int | None = None,
                 mode: str | None = None, inverse_loss: str | None = None, reward_loss: str = "sign",
                 head_hidden: dict | None = None, mlp_hidden: Sequence[int] = (64, 64),
                 mmd_bandwidths: Sequence[float] = DEFAULT_BANDWIDTHS, domain_on: str = "state",
                 spr: dict | None = None):
        super().__init__()
        if domain_on not in DOMAIN_TARGETS:
            raise ValueError(f"domain_on={domain_on!r}; choose one of {DOMAIN_TARGETS}")
        self.domain_on = domain_on
        if isinstance(layout, StateLayout):
            if mode not in (None, layout.mode) or state_dim not in (None, layout.state_dim):
                raise ValueError(f"mode={mode!r}, state_dim={state_dim!r} disagree with the given layout {layout}; "
                                 "leave them out when passing a StateLayout")
        else:
            layout = StateLayout(layout, mode or "split", state_dim)
        self.layout, self.state_dim = layout, layout.state_dim
        self.observation_space, self.action_space = observation_space, action_space
        self.mmd_bandwidths = tuple(mmd_bandwidths)
        #: the domain prior's distance, ``(pulled (B, dim), experts (K, dim), bandwidths) -> scalar``; replace it to
        #: train with your own estimator (notebook 07)
        self.domain_distance = mmd2
        self.encoder = make_encoder(observation_space, self.state_dim, mlp_hidden)
        self.decoder = make_decoder(observation_space, self.state_dim, mlp_hidden) if "autoencoder" in layout else None
        width = {name: s.stop - s.start for name, s in layout.slices.items()}
        head_hidden = dict(head_hidden or {})
        unknown = set(head_hidden) - {"forward", "inverse", "reward"}
        if unknown:
            raise ValueError(f"head_hidden has keys {sorted(unknown)}; accepted: 'forward', 'inverse', 'reward'")
        hidden = {name: {"hidden": tuple(head_hidden[name])} if name in head_hidden else {} for name in width}
        # the prior heads, None where the layout leaves a prior out
        self.forward_model = (ForwardModel(width["forward"], action_space, **hidden["forward"])
                              if "forward" in layout else None)
        self.inverse_model = (InverseModel(width["inverse"], action_space, loss=inverse_loss, **hidden["inverse"])
                              if "inverse" in layout else None)
        self.reward_model = (RewardModel(width["reward"], loss=reward_loss, **hidden["reward"])
                             if "reward" in layout else None)
        self.self_predictive = (SelfPredictiveModel(self.encoder, layout.slices["self_predictive"], action_space,
                                                    **(spr or {}))
                                if "self_predictive" in layout else None)
        if "domain" in layout and domain_on == "forward" and (
                self.forward_model is None or layout.slices["domain"] != layout.slices["forward"]):
            raise ValueError("domain_on='forward' applies the MMD to the forward model's prediction: the layout needs a "
                             "forward prior and a domain item sharing its slice, e.g. 'forward:1:10 domain:1:-1'")

    @classmethod
    def from_config(cls, observation_space: gym.Space, action_space: gym.Space, cfg: SRLConfig,
                    domain_on: str = "state") -> "SRLModel":
        """The SRL model a POAR or decoupled config describes, for an env's spaces."""
        return cls(observation_space, action_space, cfg.state_layout(), inverse_loss=cfg.inverse_loss,
                   reward_loss=cfg.reward_loss, mlp_hidden=cfg.mlp_hidden, domain_on=domain_on,
                   spr={"horizon": cfg.spr_horizon, "tau": cfg.spr_tau, "target": cfg.spr_target})

    def after_step(self) -> None:
        """What follows each optimizer step of the SRL model: the self-predictive prior's target moves (if any)."""
        if self.self_predictive is not None:
            self.self_predictive.update_target()

    # -- inputs ---------------------------------------------------------------------------------------------------
    @property
    def device(self) -> torch.device:
        return next(self.parameters()).device

    def _obs(self, obs) -> torch.Tensor:
        obs = torch.as_tensor(obs, device=self.device)
        return obs if obs.dtype == torch.uint8 else obs.to(torch.float32)

    def _actions(self, actions) -> torch.Tensor:
        kind = torch.long if isinstance(self.action_space, gym.spaces.Discrete) else torch.float32
        return torch.as_tensor(actions, device=self.device).to(kind)

    def _floats(self, values) -> torch.Tensor | None:
        return None if values is None else torch.as_tensor(values, device=self.device).to(torch.float32)

    # -- states ---------------------------------------------------------------------------------------------------
    def encode(self, obs) -> torch.Tensor:
        """phi: ``(B, *obs_shape)`` -> ``(B, state_dim)``, with gradients."""
        return self.encoder(self._obs(obs))

    @torch.no_grad()
    def predict_states(self, obs, batch_size: int = 512) -> np.ndarray:
        """phi without gradients, in chunks: ``(N, *obs_shape)`` array -> ``(N, state_dim)`` float32 numpy."""
        chunks = [self.encode(obs[i:i + batch_size]).cpu() for i in range(0, len(obs), batch_size)]
        return torch.cat(chunks).numpy()

    # -- losses ---------------------------------------------------------------------------------------------------
    def loss(self, obs, actions, rewards, next_obs, mask=None, domain_samples=None):
        """L_SRL on a batch of B transitions (o_t, a_t, r_t, o_t+1).

        ``obs``, ``next_obs`` ``(B, *obs_shape)``; ``actions`` ``(B,)`` (Discrete) or ``(B, A)``; ``rewards`` ``(B,)``;
        ``mask`` ``(B,)``, false for a transition that crosses an episode reset; ``domain_samples`` ``(K, dim)`` expert
        coordinates for the domain prior. Returns ``(total, {name: loss})``. Both frames go through the encoder and
        decoder in one batch; when the transitions are consecutive, ``loss_from_sequence`` halves that work.
        """
        obs, next_obs = self._obs(obs), self._obs(next_obs)
        batch = len(obs)
        frames = torch.cat([obs, next_obs])
        states = self.encoder(frames)
        losses = {}
        if self.decoder is not None:
            decoded = self.decoder(states)
            # o_t is always a real frame; o_t+1 of a masked transition may be a placeholder, so it is masked too
            losses["autoencoder"] = 0.5 * (reconstruction_loss(decoded[:batch], obs)
                                           + reconstruction_loss(decoded[batch:], next_obs, mask))
        actions, mask = self._actions(actions), self._floats(mask)
        losses.update(self._transition_losses(states[:batch], states[batch:], actions,
                                              self._floats(rewards), mask, states[:batch], domain_samples))
        if self.self_predictive is not None:  # each transition a sequence of two frames: one step ahead
            losses["self_predictive"] = self.self_predictive.loss(
                torch.stack([states[:batch], states[batch:]], 1), torch.stack([obs, next_obs], 1), actions[:, None],
                None if mask is None else mask[:, None])
        return self._weighted(losses)

    def loss_from_sequence(self, obs_seq, actions, rewards, mask=None, domain_samples=None,
                           reconstruct_every: int = 1):
        """L_SRL on consecutive frames, each encoded and decoded once: s_t and s_t+1 are slices of the same states.

        One sequence: ``obs_seq`` ``(T+1, *obs_shape)``, ``actions`` ``(T,)``/``(T, A)``, ``rewards`` ``(T,)``,
        ``mask`` ``(T,)`` (transition t goes from frame t to frame t+1; false where that crosses a reset, frame t+1
        being the next episode's first). Or N sequences at once: ``(N, T+1, *obs_shape)``, ``(N, T)``, ... .
        Reconstruction averages over all N (T+1) frames, each a real observation (every k-th with
        ``reconstruct_every=k``, see ``loss_on_states``). Returns ``(total, {name: loss})``.
        """
        obs_seq = self._obs(obs_seq)
        actions, rewards, mask = self._actions(actions), self._floats(rewards), self._floats(mask)
        obs_shape = tuple(self.observation_space.shape)
        if obs_seq.ndim == len(obs_shape) + 1:  # one sequence: make it a batch of one
            obs_seq, actions = obs_seq[None], actions[None]
            rewards = None if rewards is None else rewards[None]
            mask = None if mask is None else mask[None]
        if obs_seq.ndim != len(obs_shape) + 2 or tuple(obs_seq.shape[2:]) != obs_shape or obs_seq.shape[1] < 2:
            raise ValueError(f"obs_seq must be (T+1, {', '.join(map(str, obs_shape))}) or (N, T+1, ...) with T >= 1, "
                             f"got {tuple(obs_seq.shape)}")
        n_seq, n_frames = obs_seq.shape[:2]
        steps = n_frames - 1
        for name, values in (("actions", actions), ("rewards", rewards), ("mask", mask)):
            if values is not None and tuple(values.shape[:2]) != (n_seq, steps):
                raise ValueError(f"{name} must have one entry per transition, (N, T) = ({n_seq}, {steps}) "
                                 f"for obs_seq {tuple(obs_seq.shape)}, got {tuple(values.shape)}")
        frames = obs_seq.reshape(n_seq * n_frames, *obs_shape)
        states = self.encoder(frames).view(n_seq, n_frames, self.state_dim)
        return self.loss_on_states(states, obs_seq, actions, rewards, mask, domain_samples, reconstruct_every)

    def loss_on_states(self, states, obs_seq, actions, rewards, mask=None, domain_samples=None,
                       reconstruct_every: int = 1):
        """``loss_from_sequence`` when the states are already computed (POAR shares them with PPO's heads).

        ``states`` ``(N, T+1, state_dim)`` = phi(``obs_seq`` ``(N, T+1, *obs_shape)``), with gradients;
        ``actions``, ``rewards``, ``mask`` ``(N, T)``. ``reconstruct_every=k`` decodes only every k-th frame: the
        decoder is the costliest part of a step, and neighbouring frames are nearly alike, so the mean over a subset
        is an unbiased and barely noisier estimate of the same loss. Returns ``(total, {name: loss})``.
        """
        if isinstance(reconstruct_every, bool) or not isinstance(reconstruct_every, int) or reconstruct_every < 1:
            raise ValueError(f"reconstruct_every must be a positive int, got {reconstruct_every!r}")
        obs_shape = tuple(self.observation_space.shape)
        obs_seq = self._obs(obs_seq)
        actions, rewards, mask = self._actions(actions), self._floats(rewards), self._floats(mask)
        n_seq, n_frames = states.shape[:2]
        steps = n_frames - 1
        frames = obs_seq.reshape(n_seq * n_frames, *obs_shape)
        flat_states = states.reshape(n_seq * n_frames, self.state_dim)
        state_t = states[:, :-1].reshape(n_seq * steps, self.state_dim)
        state_next = states[:, 1:].reshape(n_seq * steps, self.state_dim)
        losses = {}
        if self.decoder is not None:
            k = reconstruct_every
            losses["autoencoder"] = reconstruction_loss(self.decoder(flat_states[::k]), frames[::k])
        flat = (lambda v: None if v is None else v.reshape(n_seq * steps, *v.shape[2:]))
        losses.update(self._transition_losses(state_t, state_next, flat(actions), flat(rewards), flat(mask),
                                              flat_states, domain_samples))
        if self.self_predictive is not None:
            losses["self_predictive"] = self.self_predictive.loss(states, obs_seq, actions, mask)
        return self._weighted(losses)

    def _transition_losses(self, state, next_state, actions, rewards, mask, frame_states, domain_samples):
        """The priors other than reconstruction, each on its slice: {name: scalar}."""
        part = self.layout.slices
        losses = {}
        if self.forward_model is not None:
            s = part["forward"]
            losses["forward"] = self.forward_model.loss(state[:, s], actions, next_state[:, s], mask)
        if self.inverse_model is not None:
            s = part["inverse"]
            losses["inverse"] = self.inverse_model.loss(state[:, s], next_state[:, s], actions, mask)
        if self.reward_model is not None:
            if rewards is None:
                raise ValueError("rewards are needed by the layout's reward prior, got None")
            s = part["reward"]
            losses["reward"] = self.reward_model.loss(state[:, s], next_state[:, s], rewards, mask)
        if "domain" in self.layout:
            if domain_samples is None:
                raise ValueError("domain_samples (K, dim) expert coordinates are needed by the layout's domain prior, "
                                 "got None")
            domain_samples = self._floats(domain_samples)
            if self.domain_on == "state":  # the paper: the slice of every frame's state
                pulled = frame_states[:, part["domain"]]
            else:  # the original's: the forward model's prediction of s_t+1, its first coordinates
                pulled = self.forward_model(state[:, part["forward"]], actions)[:, :domain_samples.shape[1]]
                if mask is not None:
                    pulled = pulled[mask > 0]
            losses["domain"] = (self.domain_distance(pulled, domain_samples, self.mmd_bandwidths) if len(pulled)
                                else domain_samples.new_zeros(()))
        return losses

    def _weighted(self, losses: dict) -> tuple[torch.Tensor, dict]:
        ordered = {name: losses[name] for name in self.layout.names}
        total = sum(self.layout.weights[name] * value for name, value in ordered.items())
        return total, ordered
