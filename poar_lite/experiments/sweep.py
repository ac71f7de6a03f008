"""The second tier of results: each method tuned as its field would tune it, by a small sweep on held-out seeds.

Every result of the first tier uses the original code's Atari settings for PPO (4 epochs x 4 minibatches over a
rollout of 8 x 128 steps, lr1_0 = 2.5e-4 annealed). The sweep asks what a practitioner asks first of PPO: how many
gradient steps per sample (the *update intensity*, epochs x minibatches) and what learning rate.

* ``sweep_ppo_gt``: ground-truth PPO over every intensity and three learning rates (each run takes seconds);
* ``sweep_ppo_pixels``: pixel PPO over a coarser set (each run takes minutes), the paper's setting among them;
* ``sweep_poar`` / ``sweep_decoupled``: with PPO's tuned update carried over, only their own knobs
  (POAR: alpha and the lr2 schedule; decoupled: its PPO phase's learning rate, and whether its frozen states are
  standardised as S-RL Toolbox's are);
* ``gt_bound``: tuned ground truth on the random target and the arm; ``after_poar``: notebook 11's methods.

All on reaching (fixed target) and circling, 100k steps, on ``SWEEP_SEEDS``, which no table reports. The pick
(``pick``) is the cheapest setting whose mean normalised regret is within ``TOLERANCE`` of the best one's, because
more epochs cost wall time: fewer, larger minibatches are far cheaper on a CPU than many small ones.
The picked settings are written down in ``TUNED`` and the tests check that the sweep in ``data/results`` still picks
them; the ``tuned`` experiment trains them on ``TUNED_SEEDS``, and ``tuned_srl`` POAR and the decoupled baseline at
the knobs their sweeps picked (``TUNED_POAR``, ``TUNED_DECOUPLED``).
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
#: pixel PPO's best setting (10 x 8) sits at the grid's top learning rate too: the same shape at 3e-3 checks the edge
PIXEL_EDGE = [(10, 8, 3e-3)]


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


def sweep_ppo_pixels_edge(seeds=None) -> list[RunSpec]:
    """Pixel PPO at the picked shape past the grid's top learning rate (``PIXEL_EDGE``)."""
    return _sweep("sweep_ppo_pixels_edge", "ppo-pixels", PIXEL_EDGE, seeds)


def paper_tier(seeds=None) -> list[RunSpec]:
    """The headline's paper-setting rows on ``TUNED_SEEDS``: pixel and ground-truth PPO at the paper's update, in
    the sweep's folder for that update (``ppo-pixels_e4m4_lr0.00025``). Table 1's own runs (``ppo-pixels``,
    ``ppo-gt``, seeds 0-2) stay as they are; these train the same settings again beside the tuned rows, under the
    grid's load, so that their wall-clock times compare."""
    return [_update_spec("paper_tier", env, method, seed, PAPER_UPDATE) for method in ("ppo-pixels", "ppo-gt")
            for env in SWEEP_ENVS for seed in seeds or TUNED_SEEDS]


def tuned(seeds=None) -> list[RunSpec]:
    """The headline's tuned rows on ``TUNED_SEEDS``: each method at the setting the sweep picked (``TUNED``)."""
    return [_update_spec("tuned", env, method, seed, setting) for method, setting in TUNED.items()
            for env in SWEEP_ENVS for seed in seeds or TUNED_SEEDS]


def pixel_update() -> tuple:
    """Pixel PPO's tuned update (epochs, minibatches, lr), which POAR and the decoupled baseline carry over."""
    if "ppo-pixels" not in TUNED:
        raise ValueError("pixel PPO's update is not picked yet: run the sweep (python -m poar_lite grid --experiment "
                         "sweep_ppo_pixels), then write its pick into sweep.TUNED")
    return TUNED["ppo-pixels"]


def srl_label(method: str, update, knob: str) -> str:
    """The folder name of an SRL method on a PPO update with its own knob: ``poar-split_e10m8_lr0.001_a1_constant``."""
    return f"{update_label(method, *update)}_{knob}"


def poar_knob(alpha: float, schedule: str) -> str:
    return f"a{alpha:g}_{schedule}"


def _poar_spec(experiment, env, method, seed, alpha, schedule, update=None):
    update = update or pixel_update()
    return _update_spec(experiment, env, method, seed, update, srl_label(method, update, poar_knob(alpha, schedule)),
                        alpha=alpha, srl_schedule=schedule)


def decoupled_knob(normalize_states: bool) -> str:
    return "rec2_norm" if normalize_states else "rec2"


def _decoupled_spec(experiment, env, method, seed, learning_rate, normalize_states=False):
    update = (*pixel_update()[:2], learning_rate)
    # every second frame decoded in the offline stage: the stage is most of the baseline's time (see DecoupledConfig)
    config = {"pretrain_reconstruct_every": 2, **({"normalize_states": True} if normalize_states else {})}
    return _update_spec(experiment, env, method, seed, update,
                        srl_label(method, update, decoupled_knob(normalize_states)), **config)


def sweep_poar(seeds=None) -> list[RunSpec]:
    """POAR-split on pixel PPO's tuned update, over its own knobs (``POAR_KNOBS``: alpha and the lr2 schedule)."""
    return [_poar_spec("sweep_poar", env, "poar-split", seed, alpha, schedule)
            for alpha, schedule in POAR_KNOBS for env in SWEEP_ENVS for seed in seeds or SWEEP_SEEDS]


def decoupled_lrs() -> list[float]:
    """The PPO-phase learning rates ``sweep_decoupled`` tries, lowest first: pixel PPO's tuned one; ground truth's,
    since the heads learn on a frozen state vector as ground truth's do; then, as the lowest won each time, the
    paper's and 1e-4 below it, so that the grid's edge does not cut the pick off."""
    return sorted({1e-4, PAPER_UPDATE[2], pixel_update()[2], TUNED["ppo-gt"][2]})


def decoupled_knobs() -> list[tuple[float, bool]]:
    """``sweep_decoupled``'s settings, ``(PPO-phase lr, standardised states)``: the raw state at each of
    ``decoupled_lrs``; then the states standardised (``DecoupledConfig.normalize_states``, as S-RL Toolbox feeds
    them to its RL), at the raw state's best lr (the paper's) and at pixel PPO's tuned one, then, as the lower won,
    at 1e-4 below it. Why the standardised state joined the sweep, with the runs that showed it: book/experiments.md,
    the decoupled sweep."""
    return ([(lr, False) for lr in decoupled_lrs()]
            + [(lr, True) for lr in sorted({1e-4, PAPER_UPDATE[2], pixel_update()[2]})])


def sweep_decoupled(seeds=None) -> list[RunSpec]:
    """The decoupled baseline (split) on pixel PPO's tuned shape, over its own knobs (``decoupled_knobs``)."""
    return [_decoupled_spec("sweep_decoupled", env, "decoupled-split", seed, lr, normalize)
            for lr, normalize in decoupled_knobs() for env in SWEEP_ENVS for seed in seeds or SWEEP_SEEDS]


def tuned_srl(seeds=None) -> list[RunSpec]:
    """The headline's SRL rows on ``TUNED_SEEDS``, on pixel PPO's tuned update: POAR-split at the knobs its sweep
    picked (``TUNED_POAR``) and the decoupled baseline at its picked knobs (``TUNED_DECOUPLED``); each only once
    its sweep has picked."""
    specs = []
    if TUNED_POAR is not None:
        specs += [_poar_spec("tuned_srl", env, "poar-split", seed, *TUNED_POAR)
                  for env in SWEEP_ENVS for seed in seeds or TUNED_SEEDS]
    if TUNED_DECOUPLED is not None:
        specs += [_decoupled_spec("tuned_srl", env, "decoupled-split", seed, *TUNED_DECOUPLED)
                  for env in SWEEP_ENVS for seed in seeds or TUNED_SEEDS]
    return specs


def gt_bound(seeds=None) -> list[RunSpec]:
    """Tuned ground-truth PPO on the two other tasks, the random target and the arm (300k steps each, as their
    pixel rows in the paper's tier), so that the bound is checked on all four tasks."""
    return [RunSpec(env, "ppo-gt", seed, 300_000, update_label("ppo-gt", *TUNED["ppo-gt"]),
                    tuple(sorted(dict(zip(("n_epochs", "n_minibatches", "learning_rate"), TUNED["ppo-gt"])).items())),
                    "gt_bound")
            for env in ("MobileRobot", "ArmButton") for seed in seeds or TUNED_SEEDS[:3]]


#: the methods after POAR (notebook 11) on the tuned update, 5 seeds: augmentation and self-prediction
AFTER_POAR_SEEDS = TUNED_SEEDS[:5]


def after_poar(seeds=None) -> list[RunSpec]:
    """DrAC's and the naive augmented PPO on pixel PPO's tuned update; POAR with the self-predictive prior in place
    of forward + inverse, and POAR with DrAC, at POAR's tuned knobs (``TUNED_POAR``; the paper's until picked)."""
    alpha, schedule = TUNED_POAR or POAR_KNOBS[0]
    specs = [_update_spec("after_poar", env, method, seed, pixel_update())
             for method in ("ppo-pixels-drac", "ppo-pixels-naive") for env in SWEEP_ENVS
             for seed in seeds or AFTER_POAR_SEEDS]
    specs += [_poar_spec("after_poar", env, method, seed, alpha, schedule)
              for method in ("poar-split-spr", "poar-split-drac") for env in SWEEP_ENVS
              for seed in seeds or AFTER_POAR_SEEDS]
    return specs


def after_poar_labels() -> list[str]:
    """The folder names of ``after_poar``'s methods (none until pixel PPO's update is picked)."""
    if "ppo-pixels" not in TUNED:
        return []
    return list(dict.fromkeys(spec.label for spec in after_poar(seeds=AFTER_POAR_SEEDS[:1])))


SWEEP_EXPERIMENTS = {"sweep_ppo_gt": sweep_ppo_gt, "sweep_ppo_gt_edge": sweep_ppo_gt_edge,
                     "sweep_ppo_pixels": sweep_ppo_pixels, "sweep_ppo_pixels_edge": sweep_ppo_pixels_edge,
                     "paper_tier": paper_tier, "tuned": tuned, "tuned_srl": tuned_srl,
                     "sweep_poar": sweep_poar, "sweep_decoupled": sweep_decoupled, "gt_bound": gt_bound,
                     "after_poar": after_poar}

#: the settings the sweep picked (``tiers.pick`` on the sweep's runs in data/results; a test checks they still are)
TUNED: dict = {"ppo-gt": (10, 4, 3e-3), "ppo-pixels": (10, 8, 1e-3)}
#: POAR's own knobs in ``sweep_poar``: (alpha, lr2 schedule); the paper's first
POAR_KNOBS = [(1e-3, "original"), (1e-3, "constant"), (1.0, "constant")]
#: POAR's knobs (alpha, lr2 schedule) that ``sweep_poar`` picked (None until it has; a test checks the pick)
TUNED_POAR: tuple | None = (1.0, "constant")
#: the decoupled baseline's knobs (PPO-phase lr, standardised states) that ``sweep_decoupled`` picked (None until it
#: has; a test checks the pick)
TUNED_DECOUPLED: tuple | None = (2.5e-4, True)
#: further tuned rows that the headline reports: ``tuned_srl``'s (POAR's and decoupled's, on PPO's tuned update)
TUNED_LABELS: tuple = tuple(dict.fromkeys(spec.label for spec in tuned_srl(seeds=TUNED_SEEDS[:1])))
