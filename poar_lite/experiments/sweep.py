"""The second tier of results: each method tuned as its field would tune it, by a small sweep on held-out seeds.

Every result of the first tier uses the original code's Atari settings for PPO (4 epochs x 4 minibatches over a
rollout of 8 x 128 steps, lr1_0 = 2.5e-4 annealed). The sweep asks what a practitioner asks first of PPO: how many
gradient steps per sample (the *update intensity*, epochs x minibatches) and what learning rate.

* ``sweep_ppo_gt``: ground-truth PPO over every intensity and three learning rates (each run takes seconds);
* ``sweep_ppo_pixels``: pixel PPO over a coarser set (each run takes minutes), the paper's setting among them;
* ``sweep_poar`` / ``sweep_decoupled``: with PPO's tuned update carried over, only their own knobs
  (POAR: alpha and the lr2 schedule; decoupled: its PPO phase's learning rate).

All on reaching (fixed target) and circling, 100k steps, on ``SWEEP_SEEDS``, which no table reports. The pick
(``pick``) is the cheapest setting whose mean normalised regret is within ``TOLERANCE`` of the best one's, because
more epochs cost wall time: fewer, larger minibatches are far cheaper on a CPU than many small ones.
The picked settings are written down in ``TUNED`` and the tests check that the sweep in ``data/results`` still picks
them; the ``tuned`` experiment trains them on ``TUNED_SEEDS``.
"""
from __future__ import annotations

from .spec import RunSpec

SWEEP_SEEDS = (100, 101)
TUNED_SEEDS = tuple(range(10))
SWEEP_ENVS = ("MobileRobot-fixed", "OmniRobotCircle")
SWEEP_STEPS = 100_000
#: a setting within this fraction of the best mean regret counts as good as the best; the cheapest of those is picked
TOLERANCE = 0.05

#: (n_epochs, n_minibatches, learning_rate); the paper's (4, 4, 2.5e-4) first
PAPER_UPDATE = (4, 4, 2.5e-4)
GT_GRID = [(e, m, lr) for e in (4, 10) for m in (4, 8, 32) for lr in (2.5e-4, 1e-3, 3e-3)]
#: ground truth's best learning rate sits at the grid's top (3e-3): the same shapes at 1e-2 check that the pick is
#: not cut off by the grid's edge (``sweep_ppo_gt_edge``; if one beats the pick, it joins GT_GRID and the pick moves)
GT_EDGE = [(e, m, 1e-2) for e in (4, 10) for m in (4, 8, 32)]
PIXEL_GRID = [PAPER_UPDATE, (4, 4, 1e-3), (4, 16, 2.5e-4), (10, 8, 2.5e-4), (10, 8, 1e-3), (10, 32, 2.5e-4)]


def update_label(method: str, n_epochs: int, n_minibatches: int, learning_rate: float) -> str:
    """The folder name of one PPO update setting: ``ppo-gt_e10m32_lr0.001``."""
    return f"{method}_e{n_epochs}m{n_minibatches}_lr{learning_rate:g}"


def _update_spec(experiment, env, method, seed, setting, label=None, **config) -> RunSpec:
    n_epochs, n_minibatches, learning_rate = setting
    config.update(n_epochs=n_epochs, n_minibatches=n_minibatches, learning_rate=learning_rate)
    return RunSpec(env, method, seed, SWEEP_STEPS, label or update_label(method, *setting),
                   tuple(sorted(config.items())), experiment)


def _sweep(experiment, method, grid, seeds) -> list[RunSpec]:
    return [_update_spec(experiment, env, method, seed, setting)
            for setting in grid for env in SWEEP_ENVS for seed in seeds or SWEEP_SEEDS]


def sweep_ppo_gt(seeds=None) -> list[RunSpec]:
    """Ground-truth PPO: 2 epoch counts x 3 minibatch counts x 3 learning rates, reaching and circling."""
    return _sweep("sweep_ppo_gt", "ppo-gt", GT_GRID, seeds)


def sweep_ppo_gt_edge(seeds=None) -> list[RunSpec]:
    """Ground-truth PPO at lr 1e-2, past the grid's top (``GT_EDGE``)."""
    return _sweep("sweep_ppo_gt_edge", "ppo-gt", GT_EDGE, seeds)


def sweep_ppo_pixels(seeds=None) -> list[RunSpec]:
    """Pixel PPO: the paper's update, a higher learning rate, and three higher intensities (``PIXEL_GRID``)."""
    return _sweep("sweep_ppo_pixels", "ppo-pixels", PIXEL_GRID, seeds)


def paper_tier(seeds=None) -> list[RunSpec]:
    """The headline's paper-setting rows on ``TUNED_SEEDS``: pixel and ground-truth PPO as Table 1 runs them (the
    same runs: seeds 0-2 are Table 1's)."""
    return [RunSpec(env, method, seed, SWEEP_STEPS, experiment="paper_tier") for method in ("ppo-pixels", "ppo-gt")
            for env in SWEEP_ENVS for seed in seeds or TUNED_SEEDS]


def tuned(seeds=None) -> list[RunSpec]:
    """The headline's tuned rows on ``TUNED_SEEDS``: each method at the setting the sweep picked (``TUNED``)."""
    return [_update_spec("tuned", env, method, seed, setting) for method, setting in TUNED.items()
            for env in SWEEP_ENVS for seed in seeds or TUNED_SEEDS]


SWEEP_EXPERIMENTS = {"sweep_ppo_gt": sweep_ppo_gt, "sweep_ppo_gt_edge": sweep_ppo_gt_edge,
                     "sweep_ppo_pixels": sweep_ppo_pixels, "paper_tier": paper_tier, "tuned": tuned}

#: the settings the sweep picked (``tiers.pick`` on the sweep's runs in data/results; a test checks they still are)
TUNED: dict = {"ppo-gt": (10, 4, 3e-3)}
#: further tuned rows that the headline reports (POAR's and decoupled's, on PPO's tuned update)
TUNED_LABELS: tuple = ()
