"""Image augmentation for RL from pixels: the random shift, and two ways of putting it into PPO.

* ``random_shift``: pad a frame by ``pad`` pixels with its border's values and crop it back at a random offset,
  i.e. translate it by up to ``pad`` pixels each way (Kostrikov et al. 2021, DrQ; Yarats et al. 2022, DrQ-v2,
  whose form this is). Padding with the border's values is clamping the pixel indices, which is what it does.
* ``NaiveAugmentedPPO``: the augmented frames simply replace the frames in PPO's minibatches. That is *wrong*:
  the ratio then compares pi(a|aug(o)) with pi_old(a|o), probabilities of the same action under two different
  observations, so it is not 1 even before the first step, and the clip no longer bounds how far the policy moves.
* ``DrACPPO``: Raileanu et al. 2021 (DrAC) keep PPO's loss on the true frames and add two regularisers on augmented
  ones, each against a stopped gradient: G_pi = KL(pi(.|o) || pi(.|aug(o))) and G_V = (V(aug(o)) - V(o))^2, weighted
  by ``drac_coef``: L = L_PPO + alpha_r (G_pi + G_V).
* ``DrACPOAR``: POAR whose RL loss carries DrAC's regularisers; like the rest of L_RL, their gradient reaches the
  shared encoder scaled by alpha (and not at all with alpha = 0).
"""
from __future__ import annotations

from dataclasses import dataclass

import torch

from .common.checks import check_fields
from .poar import POAR, POARConfig
from .ppo import PPO, PPOConfig


def random_shift(frames: torch.Tensor, pad: int = 4, generator: torch.Generator | None = None,
                 shifts: torch.Tensor | None = None) -> torch.Tensor:
    """Each frame of ``frames (B, H, W, C)`` (any dtype) translated by its own ``(dy, dx)`` in ``[-pad, pad]``,
    the border's values filling what comes in; same shape and dtype. ``shifts (B, 2)``: the shifts to apply
    (default: drawn uniformly from ``generator``); a shift of (0, 0) leaves a frame as it is."""
    if frames.ndim != 4:
        raise ValueError(f"random_shift wants frames of shape (B, H, W, C), got {tuple(frames.shape)}")
    if not isinstance(pad, int) or pad < 0:
        raise ValueError(f"random_shift: pad must be a non-negative int, got {pad!r}")
    B, H, W, _ = frames.shape
    if shifts is None:
        shifts = torch.randint(-pad, pad + 1, (B, 2), generator=generator)
    shifts = torch.as_tensor(shifts, dtype=torch.long).to(frames.device)
    if shifts.shape != (B, 2) or shifts.abs().max() > pad:
        raise ValueError(f"random_shift: shifts must be (B, 2) = ({B}, 2) within [-{pad}, {pad}], got "
                         f"{tuple(shifts.shape)}")
    # output pixel (i, j) of frame b is input pixel (i - dy, j - dx), clamped to the frame: the border replicated
    rows = (torch.arange(H, device=frames.device)[None, :] - shifts[:, :1]).clamp(0, H - 1)  # (B, H)
    cols = (torch.arange(W, device=frames.device)[None, :] - shifts[:, 1:]).clamp(0, W - 1)  # (B, W)
    batch = torch.arange(B, device=frames.device)[:, None, None]
    return frames[batch, rows[:, :, None], cols[:, None, :]]


def drac_regularisers(logits, value, aug_logits, aug_value) -> tuple[torch.Tensor, torch.Tensor]:
    """DrAC's two terms on a minibatch: ``G_pi = mean KL(pi(.|o) || pi(.|aug o))`` and ``G_V = mean (V(aug o) -
    V(o))^2``, the true frame's policy and value detached (targets, not trained by these terms). Logits
    ``(B, n_actions)``, values ``(B,)``."""
    target = torch.log_softmax(logits.detach(), -1)
    log_aug = torch.log_softmax(aug_logits, -1)
    g_pi = (target.exp() * (target - log_aug)).sum(-1).mean()
    g_v = ((aug_value - value.detach()) ** 2).mean()
    return g_pi, g_v


@dataclass
class AugmentedPPOConfig(PPOConfig):
    """PPO's settings and the augmentation's."""

    shift_pad: int = 4
    """the random shift's largest translation, in pixels (DrQ-v2: 4 at 84x84)"""
    drac_coef: float = 0.1
    """DrAC's alpha_r, the weight of G_pi + G_V (DrAC: 0.1 for its random crop on Procgen)"""

    def __post_init__(self):
        super().__post_init__()
        check_fields(self, non_negative=("shift_pad", "drac_coef"))
        if not isinstance(self.shift_pad, int):
            raise ValueError(f"AugmentedPPOConfig.shift_pad must be an int, got {self.shift_pad!r}")


@dataclass
class AugmentedPOARConfig(AugmentedPPOConfig, POARConfig):
    """POAR's settings and the augmentation's."""


class AugmentedPPO(PPO):
    """What the two augmented PPOs share: their config, and frames to shift."""

    config_class = AugmentedPPOConfig

    def build(self):
        super().build()
        if not self.pixels:
            raise ValueError(f"{type(self).__name__} shifts frames: use it with obs_mode='pixels'")


def with_drac(learner, loss, metrics: dict, logits, value, batch: dict, index: torch.Tensor, detach_states=False):
    """``loss`` + alpha_r (G_pi + G_V) on shifted copies of the minibatch's frames ``batch["obs"][index]``;
    ``detach_states``: the shifted frames' states carry no gradient to the encoder. Returns (loss, metrics)."""
    obs = batch["obs"].index_select(0, index.to(batch["obs"].device)).to(learner.device)
    states = learner.agent.encoder(random_shift(obs, learner.config.shift_pad, learner.generator))
    aug_logits, aug_value = learner.agent.heads(states.detach() if detach_states else states)
    g_pi, g_v = drac_regularisers(logits, value, aug_logits, aug_value)
    metrics.update({"losses/drac_policy": g_pi.item(), "losses/drac_value": g_v.item()})
    return loss + learner.config.drac_coef * (g_pi + g_v), metrics


class DrACPPO(AugmentedPPO):
    """PPO with DrAC's regularisers on randomly shifted frames (its loss on the true frames, as PPO's)."""

    algorithm = "ppo-drac"

    def loss(self, logits, value, batch: dict, index: torch.Tensor):
        return with_drac(self, *super().loss(logits, value, batch, index), logits, value, batch, index)


class DrACPOAR(POAR):
    """POAR with DrAC's regularisers in its RL loss (its priors and their optimizer as POAR's)."""

    algorithm = "poar-drac"
    config_class = AugmentedPOARConfig

    def build(self):
        super().build()
        if not self.pixels:
            raise ValueError("DrACPOAR shifts frames: use it with obs_mode='pixels'")

    def loss(self, logits, value, batch: dict, index: torch.Tensor):
        return with_drac(self, *super().loss(logits, value, batch, index), logits, value, batch, index,
                         detach_states=self.config.alpha == 0)


class NaiveAugmentedPPO(AugmentedPPO):
    """The mistake to understand: PPO whose minibatch frames are replaced by shifted ones, ratio included."""

    algorithm = "ppo-naive-augment"

    def minibatch_obs(self, obs: torch.Tensor) -> torch.Tensor:
        return random_shift(obs, self.config.shift_pad, self.generator)
