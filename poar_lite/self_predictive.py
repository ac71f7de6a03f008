"""The self-predictive prior (after SPR, Schwarzer et al. 2021): predict your own future states, K steps ahead.

From s_t and the actions a_t .. a_t+K-1, a latent transition model h rolls the state forward,
z_t = s_t, z_t+k = z_t+k-1 + h(z_t+k-1, a_t+k-1), and each prediction is compared with what a *target* encoder makes
of the frame that really came, o_t+k. Both go through a projection g; the online side adds a predictor q:

    L_self_predictive = mean over k = 1..K of  1 - cos( q(g(z_t+k)),  g_target(phi_target(o_t+k)) )

The target encoder phi_target and projection g_target are exponential moving averages of phi and g, updated after
each optimizer step, ``theta_target <- tau theta_target + (1 - tau) theta``, and get no gradient (``tau = 0`` keeps
the stopped gradient and drops the average). With phi itself as the target, gradients on both sides
(``target="online"``), the encoder can make its own targets easy to predict by letting the states say less. A
constant state is ruled out here, as the projections are centred over the batch (a constant centres to zero, whose
cosine is 0: a loss of 1, as for unrelated vectors), but the states can still crowd into a few directions: notebook
11 measures that with the effective rank. Transitions that cross an episode reset end the rollout: a prediction k
steps ahead counts only if none of the k transitions crossed one.

On a split layout the prior reads and predicts its own slice of s, and the target encoder's output is cut to the
same slice. It needs consecutive frames, so its K is at most the window the frames come in (POAR's ``srl_window``,
``train_srl``'s ``window``); on single transitions it predicts one step.
"""
from __future__ import annotations

import copy

import gymnasium as gym
import torch
import torch.nn.functional as F
from torch import nn

from .encoder import make_mlp, masked_mean
from .forward import action_dim, action_input

#: where the prediction's targets come from: a moving average of phi (SPR's), or phi itself with gradients
TARGETS = ("ema", "online")


def cosine_loss(prediction: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """``1 - cos`` per row: ``(B, P), (B, P) -> (B,)``; 0 when the two point the same way, 2 when opposite."""
    return 1 - F.cosine_similarity(prediction, target, dim=-1)


def centred(x: torch.Tensor) -> torch.Tensor:
    """``x`` minus its mean over every row (all axes but the last): the frames of one task look alike, so
    uncentred projections share one large common direction and every cosine is near 1 whatever the state holds
    (what the batch normalisation in SPR's and BYOL's heads prevents). Centring also rules out the bluntest
    collapse: a state that is the same for every frame centres to zero."""
    return x - x.reshape(-1, x.shape[-1]).mean(0)


def ema_update(target: nn.Module, online: nn.Module, tau: float) -> None:
    """``theta_target <- tau theta_target + (1 - tau) theta`` for every parameter, in place, without gradients."""
    with torch.no_grad():
        for p_target, p in zip(target.parameters(), online.parameters()):
            p_target.mul_(tau).add_(p, alpha=1 - tau)


class SelfPredictiveModel(nn.Module):
    """The prior's networks: transition h, projection g, predictor q, and the moving-average targets.

    ``encoder``: phi, whose copy becomes phi_target; ``state_slice``: the prior's part of s; ``horizon``: K;
    ``tau``: the moving average's rate (0 copies phi at every update: a stopped gradient and no average).
    """

    def __init__(self, encoder: nn.Module, state_slice: slice, action_space: gym.Space, horizon: int = 5,
                 tau: float = 0.99, target: str = "ema", projection_dim: int = 32, hidden=(64,)):
        super().__init__()
        if target not in TARGETS:
            raise ValueError(f"self-predictive target={target!r}; choose one of {TARGETS}")
        if not 0 <= tau < 1:
            raise ValueError(f"self-predictive tau must be in [0, 1), got {tau!r}")
        self.state_slice, self.action_space = state_slice, action_space
        self.horizon, self.tau, self.target = int(horizon), float(tau), target
        width = state_slice.stop - state_slice.start
        self.transition = make_mlp(width + action_dim(action_space), hidden, width)
        self.projection = make_mlp(width, (), projection_dim)
        self.predictor = make_mlp(projection_dim, (), projection_dim)
        # the targets are copies that only ``update_target`` changes; "online" uses phi and g themselves instead
        self.target_encoder = copy.deepcopy(encoder).requires_grad_(False) if target == "ema" else None
        self.target_projection = copy.deepcopy(self.projection).requires_grad_(False) if target == "ema" else None
        self._online_encoder = [encoder]  # a list: phi is the SRL model's module, not a second copy of it here

    def target_states(self, frames: torch.Tensor, states: torch.Tensor) -> torch.Tensor:
        """The targets' projections of every frame: ``(..., *obs_shape)`` -> ``(..., projection_dim)``;
        ``states``: phi's own states of the same frames, used (with their gradients) when ``target="online"``."""
        if self.target == "online":
            return centred(self.projection(states[..., self.state_slice]))
        with torch.no_grad():
            shape = frames.shape[:states.ndim - 1]
            flat = self.target_encoder(frames.reshape(-1, *frames.shape[len(shape):]))
            return centred(self.target_projection(flat[:, self.state_slice])).reshape(*shape, -1)

    def rollout(self, state: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        """h applied K times: ``state (B, D)`` (the slice), ``actions (B, K)`` or ``(B, K, A)`` -> ``(B, K, D)``."""
        predicted = []
        z = state
        for k in range(actions.shape[1]):
            z = z + self.transition(torch.cat([z, action_input(actions[:, k], self.action_space)], dim=1))
            predicted.append(z)
        return torch.stack(predicted, dim=1)

    def loss(self, states: torch.Tensor, frames: torch.Tensor, actions: torch.Tensor,
             mask: torch.Tensor | None = None) -> torch.Tensor:
        """The prior's loss on N sequences: ``states (N, T+1, state_dim)`` = phi(``frames (N, T+1, *obs_shape)``),
        ``actions (N, T)`` or ``(N, T, A)``, ``mask (N, T)`` (false where transition t crosses a reset).

        Every start t with t + K <= T rolls K steps (K = min(horizon, T)); the loss averages 1 - cos over the
        starts and steps that do not cross a reset."""
        n_seq, n_frames = states.shape[:2]
        steps = n_frames - 1
        k = min(self.horizon, steps)
        targets = self.target_states(frames, states)  # (N, T+1, P)
        starts = torch.arange(steps - k + 1, device=states.device)
        ahead = starts[:, None] + torch.arange(k, device=states.device)  # (S, K): transition t + j
        begin = states[:, starts][..., self.state_slice].reshape(-1, self.state_slice.stop - self.state_slice.start)
        acts = actions[:, ahead].reshape(n_seq * len(starts), k, *actions.shape[2:])
        predicted = self.rollout(begin, acts)  # (N S, K, D)
        prediction = self.predictor(centred(self.projection(predicted)))
        target = targets[:, ahead + 1].reshape(n_seq * len(starts), k, -1)
        per_step = cosine_loss(prediction, target)  # (N S, K)
        valid = None
        if mask is not None:  # step j counts only if transitions t .. t + j are all within one episode
            valid = mask.to(per_step.dtype)[:, ahead].reshape(n_seq * len(starts), k).cumprod(dim=1)
        return masked_mean(per_step.reshape(-1), None if valid is None else valid.reshape(-1))

    def update_target(self) -> None:
        """One moving-average step of phi_target and g_target towards phi and g (after each optimizer step)."""
        if self.target == "ema":
            ema_update(self.target_encoder, self._online_encoder[0], self.tau)
            ema_update(self.target_projection, self.projection, self.tau)
