"""The methods compared in the paper, by name: ``make_model("poar-split", "poar_lite/MobileRobot-v0", seed=0)``.

=====================  ==========================================================================
name                   what it is
=====================  ==========================================================================
``ppo-pixels``         PPO end to end from pixels (the CNN learns from the RL loss only)
``ppo-gt``             PPO on the ground-truth coordinates (``obs_mode="state"``, separate tanh MLPs for pi and V):
                       the upper reference
``decoupled-split``    SRL pretrained on random frames, frozen, then PPO; split layout
``decoupled-combined`` the same with every prior on the whole state
``poar-split``         POAR: PPO and the priors trained together online; split layout
``poar-combined``      POAR with every prior on the whole state
``a2c-pixels``         Stable-Baselines3's A2C from pixels on our CNN (Table 1's A2C; ``baselines.py``)
``ppo-lstm-pixels``    sb3-contrib's RecurrentPPO from pixels on our CNN (Table 1's PPO with an LSTM policy)
``poar-split-spr``     POAR with the self-predictive prior in place of forward + inverse (``self_predictive.py``)
``poar-combined-spr``  the same, every prior on the whole state
``decoupled-*-spr``    the decoupled baseline with that layout, split or combined
``ppo-pixels-drac``    pixel PPO with DrAC's regularisers on randomly shifted frames (``augmentation.py``)
``ppo-pixels-naive``   pixel PPO with shifted frames inside its ratio: the mistake DrAC avoids
``poar-split-drac``    POAR (split) with DrAC's regularisers in its RL loss
=====================  ==========================================================================

The last two need ``pip install -e '.[bench]'``; without it their runs fail with that message and the others go on.
"""
from __future__ import annotations

import dataclasses

from ..augmentation import AugmentedPOARConfig, AugmentedPPOConfig, DrACPOAR, DrACPPO, NaiveAugmentedPPO
from ..decoupled import Decoupled, DecoupledConfig
from .baselines import A2CBaseline, A2CConfig, LSTMBaseline, LSTMConfig
from ..layout import DEFAULT_LAYOUT
from ..poar import POAR, POARConfig
from ..ppo import PPO, PPOConfig


def combined_layout(split_layout: str) -> str:
    """The same priors and weights with every prior on the whole state: ``"inverse:1:20"`` -> ``"inverse:1"``."""
    return " ".join(item.rsplit(":", 1)[0] for item in split_layout.split())


#: the same priors and weights as the split default, every one on all 230 dims of s
COMBINED_LAYOUT = combined_layout(DEFAULT_LAYOUT)
COMBINED_STATE_DIM = 230
#: the self-predictive prior takes the slice of forward and inverse (10 + 20 dims), the other priors stay
SPR_LAYOUT = "autoencoder:1:200 reward:5:-1 self_predictive:1:30"

#: name -> (class, config class, config overrides, env kwargs)
METHODS = {
    "ppo-pixels": (PPO, PPOConfig, {}, {}),
    "ppo-gt": (PPO, PPOConfig, {}, {"obs_mode": "state"}),
    "decoupled-split": (Decoupled, DecoupledConfig, {"mode": "split"}, {}),
    "decoupled-combined": (Decoupled, DecoupledConfig,
                           {"mode": "combined", "layout": COMBINED_LAYOUT, "state_dim": COMBINED_STATE_DIM}, {}),
    "poar-split": (POAR, POARConfig, {"mode": "split"}, {}),
    "poar-combined": (POAR, POARConfig,
                      {"mode": "combined", "layout": COMBINED_LAYOUT, "state_dim": COMBINED_STATE_DIM}, {}),
    "poar-split-spr": (POAR, POARConfig, {"mode": "split", "layout": SPR_LAYOUT}, {}),
    "poar-combined-spr": (POAR, POARConfig, {"mode": "combined", "layout": combined_layout(SPR_LAYOUT),
                                             "state_dim": COMBINED_STATE_DIM}, {}),
    "decoupled-split-spr": (Decoupled, DecoupledConfig, {"mode": "split", "layout": SPR_LAYOUT}, {}),
    "decoupled-combined-spr": (Decoupled, DecoupledConfig, {"mode": "combined", "layout": combined_layout(SPR_LAYOUT),
                                                            "state_dim": COMBINED_STATE_DIM}, {}),
    "a2c-pixels": (A2CBaseline, A2CConfig, {}, {}),
    "ppo-lstm-pixels": (LSTMBaseline, LSTMConfig, {}, {}),
    "ppo-pixels-drac": (DrACPPO, AugmentedPPOConfig, {}, {}),
    "ppo-pixels-naive": (NaiveAugmentedPPO, AugmentedPPOConfig, {}, {}),
    "poar-split-drac": (DrACPOAR, AugmentedPOARConfig, {"mode": "split"}, {}),
}


def method_config(method: str, **overrides):
    """The config of ``method`` with ``overrides`` (any config field; ``env_kwargs`` is merged, not replaced)."""
    if method not in METHODS:
        raise ValueError(f"method={method!r} is unknown; choose one of {list(METHODS)}")
    _, config_class, defaults, env_kwargs = METHODS[method]
    known = {f.name for f in dataclasses.fields(config_class)}
    unknown = sorted(set(overrides) - known)
    if unknown:
        raise ValueError(f"unknown config field(s) {unknown} for method {method!r} ({config_class.__name__}); "
                         f"accepted: {', '.join(sorted(known))}")
    fields = {**defaults, **overrides}
    fields["env_kwargs"] = {**env_kwargs, **overrides.get("env_kwargs", {})}
    return config_class(**fields)


#: algorithm name (as a checkpoint records it) -> learner class
LEARNERS = {cls.algorithm: cls for cls, *_ in METHODS.values()}


def make_model(method: str, env_id: str, run_dir=None, **overrides):
    """A ready-to-learn model of ``method`` on ``env_id``; ``overrides`` are config fields (e.g. ``seed=1``)."""
    config = method_config(method, **overrides)
    return METHODS[method][0](env_id, config, run_dir=run_dir)
