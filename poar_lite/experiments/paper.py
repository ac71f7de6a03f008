"""The paper's experiments (section 4) as lists of runs (``spec.RunSpec``): what ``python -m poar_lite grid`` trains.

Budgets (all 64x64 pixels, 8 envs x 128 steps per update, 3 seeds):

* MobileRobot-fixed and OmniRobotCircle, 100k steps: the budget in which pixel PPO and POAR visibly learn the
  fixed-target reaching task on a CPU (notebook 06), so the comparison says something; the circling task gets the
  same budget. The paper trained for millions of steps; curves over 100k steps measure early sample efficiency,
  which is what policy regret rewards most anyway.
* the alpha and weight ablations, 60k steps: the part of the 100k curves where the methods differ most; their
  regret is set against pixel PPO's over the same first 60k steps. The decoupled baseline's weight rows run 100k
  steps (its offline stage costs the same whatever the RL budget) and sit beside Table 1's decoupled-split.
* MobileRobot with a random target, run on request (``EXTRA_EXPERIMENTS``), for *the random-target bar*: 0.8 of the
  expert's return within 1M steps, with less regret than pixel PPO. ``random_target``: ground-truth PPO, pixel PPO
  and POAR over 300k steps; ``reward_weight``: POAR with more weight on the reward prior, and
  ``random_target_alpha``: POAR with alpha = 1, the same 300k; ``random_target_1m``: that POAR, and the same with the
  original's decaying lr2, against pixel PPO over the bar's full 1M steps (folder ``MobileRobot-1M``).
* ``precision``: pixel PPO and POAR in bfloat16 on MobileRobot-fixed, 100k steps.
* ArmButton, 100k steps: its MuJoCo frames cost far more than the 2-D ones.

The default grid is not cut down although it takes many core-hours (``grid --list`` prints the estimate, the book's
benchmarks page what it took), most of them the decoupled baseline's offline stage, the original's recipe of random
episodes and SRL steps: shortening it would weaken the baseline. The other ways to cut it cost something the
comparisons need (3 seeds, 64x64 pixels, the circling task). Instead the grid resumes: ``--experiment`` / ``--env`` /
``--method`` / ``--seeds`` pick a part, and a second call continues where the first stopped.
"""
from __future__ import annotations

from .methods import combined_layout
from .spec import ENVS, RunSpec  # noqa: F401  (ENVS: the grid's env folders, importable from here too)



def _spec(experiment, env, method, seed, steps, label="", **config) -> RunSpec:
    return RunSpec(env, method, seed, steps, label, tuple(sorted(config.items())), experiment)


DEFAULT_SEEDS = (0, 1, 2)
TABLE1_METHODS = ("ppo-pixels", "ppo-gt", "decoupled-split", "decoupled-combined", "poar-split", "poar-combined")


def table1(seeds=None) -> list[RunSpec]:
    """The paper's Table 1 (circling) and the reaching rows of its Table 2 and Fig. 4a: every method on reaching
    (fixed target) and circling, 100k steps. Table 1's other baselines are ``sb3_baselines``."""
    return [_spec("table1", env, method, seed, 100_000)
            for env in ("MobileRobot-fixed", "OmniRobotCircle") for method in TABLE1_METHODS
            for seed in seeds or DEFAULT_SEEDS]


SB3_BASELINES = ("a2c-pixels", "ppo-lstm-pixels")


def sb3_baselines(seeds=None) -> list[RunSpec]:
    """Table 1's A2C and PPO with an LSTM policy (Stable-Baselines3 and sb3-contrib on our CNN, ``baselines.py``) on
    reaching (fixed target) and circling, 100k steps like the table's other rows. Apart from ``table1`` because they
    need ``pip install -e '.[bench]'``. ACER has no maintained PyTorch implementation and is not reproduced."""
    return [_spec("sb3_baselines", env, method, seed, 100_000)
            for env in ("MobileRobot-fixed", "OmniRobotCircle") for method in SB3_BASELINES
            for seed in seeds or DEFAULT_SEEDS]


def random_target(seeds=None) -> list[RunSpec]:
    """The random-target bar's first runs: MobileRobot with a random target. Ground-truth PPO 300k; pixel PPO and
    POAR (the original's decaying lr2 and a constant one, see ``schedule``) over the same 300k, the most this grid
    affords for 3 seeds of POAR; the bar allows 1M."""
    seeds = seeds or DEFAULT_SEEDS
    return ([_spec("random_target", "MobileRobot", "ppo-gt", s, 300_000) for s in seeds]
            + [_spec("random_target", "MobileRobot", m, s, 300_000) for m in ("ppo-pixels", "poar-split") for s in seeds]
            + [_spec("random_target", "MobileRobot", "poar-split", s, 300_000, "poar-split_srl=constant",
                     srl_schedule="constant") for s in seeds])


#: the default split layout with the reward prior weighted 20 instead of 5
REWARD20_LAYOUT = "autoencoder:1:200 reward:20:-1 inverse:2:20 forward:1:10"


def reward_weight(seeds=None) -> list[RunSpec]:
    """Why POAR's states miss the random target (notebook 09): only the reward prior needs the target, and it is
    weighted 5 against the reconstruction's 1 over 4096 pixels. POAR-split with a constant lr2 and the reward prior
    weighted 20, MobileRobot with a random target, 300k steps (2 seeds: a first test of that reading)."""
    return [_spec("reward_weight", "MobileRobot", "poar-split", s, 300_000, "poar-split_r20_srl=constant",
                  layout=REWARD20_LAYOUT, srl_schedule="constant") for s in seeds or (0, 1)]


def random_target_alpha(seeds=None) -> list[RunSpec]:
    """Second reading of POAR's miss on the random target: with alpha = 0.001 the encoder learns mostly from the
    priors (Adam's epsilon cuts optimizer 1's step on phi several times over, notebook 06), and no prior needs the
    target's place except the reward's, whose +1 is rare. Pixel PPO's own encoder does learn it, slowly (its curve
    still rises at 300k). POAR-split with alpha = 1 (the RL gradient trains phi in full, the priors too) and a
    constant lr2, the same 300k steps, 2 seeds."""
    return [_spec("random_target_alpha", "MobileRobot", "poar-split", s, 300_000, "poar-split_alpha=1_srl=constant",
                  alpha=1.0, srl_schedule="constant") for s in seeds or (0, 1)]


def random_target_1m(seeds=None) -> list[RunSpec]:
    """The random-target bar at its full budget: MobileRobot with a random target, 1M steps, pixel PPO against the
    one POAR variant that beat it at 300k (``random_target_alpha``: alpha = 1, a constant lr2), and the same POAR with
    the original's decaying lr2 (the default ``srl_schedule``: the priors fade out after ~200k steps, so the RL
    gradient alone shapes phi from then on; a test of whether the priors hold POAR back late, where the constant-lr2
    runs level off). Folder ``MobileRobot-1M``."""
    seeds = seeds or DEFAULT_SEEDS
    return ([_spec("random_target_1m", "MobileRobot-1M", "poar-split", s, 1_000_000,
                   "poar-split_alpha=1_srl=constant", alpha=1.0, srl_schedule="constant") for s in seeds]
            + [_spec("random_target_1m", "MobileRobot-1M", "poar-split", s, 1_000_000, "poar-split_alpha=1",
                     alpha=1.0) for s in seeds]
            + [_spec("random_target_1m", "MobileRobot-1M", "ppo-pixels", s, 1_000_000) for s in seeds])


def precision(seeds=None) -> list[RunSpec]:
    """Does ``precision="bfloat16"`` (faster steps on CPUs with bfloat16 units, ``python -m poar_lite.bench.rl``)
    learn what float32 learns? Pixel PPO and POAR-split with a constant lr2 on MobileRobot-fixed, 100k steps, 3 seeds,
    beside Table 1's and ``schedule``'s float32 runs of the same commands."""
    seeds = seeds or DEFAULT_SEEDS
    return ([_spec("precision", "MobileRobot-fixed", "ppo-pixels", s, 100_000, "ppo-pixels_bf16",
                   precision="bfloat16") for s in seeds]
            + [_spec("precision", "MobileRobot-fixed", "poar-split", s, 100_000, "poar-split_srl=constant_bf16",
                     srl_schedule="constant", precision="bfloat16") for s in seeds])


ALPHAS = (0.0, 1e-3, 1e-2, 1e-1, 1.0)


ABLATION_STEPS = 60_000


def alpha(seeds=None) -> list[RunSpec]:
    """The paper's Fig. 4b (there on the omnirobot): POAR-split on MobileRobot-fixed with alpha in 0, 1e-3, ..., 1 (60k steps; their
    regret is compared with the first 60k steps of Table 1's pixel PPO runs)."""
    return [_spec("alpha", "MobileRobot-fixed", "poar-split", seed, ABLATION_STEPS,
                  f"poar-split_alpha={a:g}_60k", alpha=a)
            for a in ALPHAS for seed in seeds or DEFAULT_SEEDS]


#: paper Table 2 rows (w_autoencoder, w_reward, w_inverse, w_forward) -> split layouts with the default dims
WEIGHT_SETTINGS = {
    "a1": "autoencoder:1:200",
    "a1i1f5": "autoencoder:1:200 inverse:1:20 forward:5:10",
    "a10i1f1": "autoencoder:10:200 inverse:1:20 forward:1:10",
    "a1i5f1": "autoencoder:1:200 inverse:5:20 forward:1:10",
}


def weights(seeds=None) -> list[RunSpec]:
    """Paper Table 2 analogue on MobileRobot-fixed: four weight settings in split mode (60k steps), beside the
    default a1r5i2f1 (alpha's 1e-3 runs); the same four plus the default in combined mode (60k: the combined default
    is trained here, since Table 1's combined runs are 100k long and the schedules depend on a run's length); and the
    four with the decoupled baseline, split, over 100k steps beside Table 1's decoupled-split."""
    seeds = seeds or DEFAULT_SEEDS
    split = [_spec("weights", "MobileRobot-fixed", "poar-split", seed, ABLATION_STEPS, f"poar-split_{name}_60k",
                   layout=layout) for name, layout in WEIGHT_SETTINGS.items() for seed in seeds]
    combined = [_spec("weights", "MobileRobot-fixed", "poar-combined", seed, ABLATION_STEPS,
                      f"poar-combined_{name}_60k", layout=combined_layout(layout))
                for name, layout in WEIGHT_SETTINGS.items() for seed in seeds]
    combined += [_spec("weights", "MobileRobot-fixed", "poar-combined", seed, ABLATION_STEPS, "poar-combined_60k")
                 for seed in seeds]
    # the decoupled baseline's cost is its offline stage (the same whatever the RL budget), so its rows run the full
    # 100k steps and sit beside Table 1's decoupled-split (the default weights) instead of a 60k default of their own
    decoupled = [_spec("weights", "MobileRobot-fixed", "decoupled-split", seed, 100_000, f"decoupled-split_{name}",
                       layout=layout) for name, layout in WEIGHT_SETTINGS.items() for seed in seeds]
    return split + combined + decoupled


def schedule(seeds=None) -> list[RunSpec]:
    """Why POAR trails pixel PPO: with the original's decaying schedule (beta = 20) optimizer 2's learning rate
    summed over a whole run is that of ~N/20 updates at lr2_0, most of it in the first tenth. POAR-split with a
    constant lr2 on MobileRobot-fixed, 100k steps, against Table 1's poar-split."""
    return [_spec("schedule", "MobileRobot-fixed", "poar-split", seed, 100_000, "poar-split_srl=constant",
                  srl_schedule="constant") for seed in seeds or DEFAULT_SEEDS]


DOMAIN_LAYOUT_2D = "autoencoder:1:200 reward:5:-1 inverse:2:20 forward:1:10 domain:1:2"


def domain(seeds=None) -> list[RunSpec]:
    """POAR-split with and without the domain-resemblance prior on MobileRobot-fixed and the circling task
    (100k steps, 3 seeds). Both with a constant lr2: under the decaying schedule the prior gets too little learning
    rate to move the state (notebook 07). MobileRobot's runs without it are ``schedule``'s."""
    demos = {"MobileRobot-fixed": "data/demos/MobileRobot.npz", "OmniRobotCircle": "data/demos/OmniRobotCircle.npz"}
    seeds = seeds or DEFAULT_SEEDS
    runs = [_spec("domain", env, "poar-split", seed, 100_000, "poar-split_domain_srl=constant",
                  layout=DOMAIN_LAYOUT_2D, demos=path, srl_schedule="constant")
            for env, path in demos.items() for seed in seeds]
    return runs + [_spec("domain", "OmniRobotCircle", "poar-split", seed, 100_000, "poar-split_srl=constant",
                         srl_schedule="constant") for seed in seeds]


DOMAIN_LAYOUT_3D = DOMAIN_LAYOUT_2D.replace("domain:1:2", "domain:1:3")
#: the arm's POAR variants: label -> config overrides (the original's schedule and a constant lr2, each with and without
#: the 3-D domain prior)
ARM_POAR_VARIANTS = {
    "poar-split": {},
    "poar-split_domain": {"layout": DOMAIN_LAYOUT_3D, "demos": "data/demos/ArmButton.npz"},
    "poar-split_srl=constant": {"srl_schedule": "constant"},
    "poar-split_domain_srl=constant": {"layout": DOMAIN_LAYOUT_3D, "demos": "data/demos/ArmButton.npz",
                                       "srl_schedule": "constant"},
}


ARM_PPO_STEPS = 300_000


def arm(seeds=None) -> list[RunSpec]:
    """The paper's Jaka result, on ArmButton: pixel PPO, ground-truth PPO, POAR with and without domain resemblance,
    each POAR both with the original's decaying lr2 and with a constant one (``schedule``, ``domain``).

    Both PPOs run 300k steps (the arm's bar: ground-truth PPO at 0.8 of the expert within 300k); the four POAR
    variants 100k, the most this grid affords for them (POAR-split on the arm costs ~8 min per 100k steps on a core,
    twelve runs), compared with the first 100k steps of the PPOs."""
    seeds = seeds or DEFAULT_SEEDS
    runs = [_spec("arm", "ArmButton", m, s, ARM_PPO_STEPS) for m in ("ppo-pixels", "ppo-gt") for s in seeds]
    return runs + [_spec("arm", "ArmButton", "poar-split", s, 100_000, label if label != "poar-split" else "", **config)
                   for label, config in ARM_POAR_VARIANTS.items() for s in seeds]


#: the default grid (``python -m poar_lite grid``); the extra experiments (the random-target bar, bfloat16) run on
#: request with ``--experiment NAME``
EXPERIMENTS = {"table1": table1, "schedule": schedule, "domain": domain, "alpha": alpha, "weights": weights,
               "arm": arm, "sb3_baselines": sb3_baselines}
EXTRA_EXPERIMENTS = {"random_target": random_target, "reward_weight": reward_weight,
                     "random_target_alpha": random_target_alpha, "random_target_1m": random_target_1m,
                     "precision": precision}
