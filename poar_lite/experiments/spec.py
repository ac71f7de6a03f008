"""What one run of the grid is: its env folder, method, config, seed and steps; its key, cost and command.

A run is keyed by what it *is*, not by the experiment that asked for it: ``<env>/<label>/seed<k>``. POAR-split with
alpha = 0.001 on MobileRobot is the same run in Table 1 and in the alpha ablation, so it is trained once.
"""
from __future__ import annotations

import json
import shlex
from dataclasses import dataclass, field

MOBILE, CIRCLE, ARM = "poar_lite/MobileRobot-v0", "poar_lite/OmniRobotCircle-v0", "poar_lite/ArmButton-v0"

#: folder name -> (Gymnasium id, env kwargs)
ENVS = {
    "MobileRobot": (MOBILE, {}),
    "MobileRobot-fixed": (MOBILE, {"random_target": False}),
    "MobileRobot-1M": (MOBILE, {}),  # the random target again: the 1M-step runs, apart from the 300k ones
    "OmniRobotCircle": (CIRCLE, {}),
    "ArmButton": (ARM, {}),
}

#: seconds per env step of each method family on one core with another run beside it (torch 1 thread, 64x64), read
#: off the grid's own wall times; ``grid --list`` turns them into estimates, and the grid trains the longest first
SECONDS_PER_STEP = {"ppo-pixels-drac": 1 / 450, "ppo-pixels": 1 / 750, "ppo-gt": 1 / 9000, "decoupled": 1 / 1400, "poar": 1 / 280,
                    "a2c": 1 / 400, "ppo-lstm": 1 / 80}
#: the decoupled baseline's offline stage: 250 random episodes, 3000 SRL steps of 256 transitions
DECOUPLED_PRETRAIN_SECONDS = 1000
ARM_RENDER_SECONDS_PER_STEP = 1 / 800


@dataclass(frozen=True)
class RunSpec:
    """One training run of the grid."""

    env: str
    """a key of ``ENVS``"""
    method: str
    """a key of ``poar_lite.experiments.methods.METHODS``"""
    seed: int
    steps: int
    label: str = ""
    """folder name of this variant (default: the method's name)"""
    config: tuple = field(default=())
    """config overrides as sorted (field, value) pairs (a tuple, so that a spec is hashable)"""
    experiment: str = field(default="", compare=False)
    """which experiment asked for it (not part of the run's identity)"""
    eval_episodes: int = 10

    @property
    def env_id(self) -> str:
        return ENVS[self.env][0]

    @property
    def overrides(self) -> dict:
        config = dict(self.config)
        config["env_kwargs"] = {**ENVS[self.env][1], **config.get("env_kwargs", {})}
        return config

    @property
    def key(self) -> str:
        return f"{self.env}/{self.label or self.method}/seed{self.seed}"

    @property
    def family(self) -> str:
        """The key of ``SECONDS_PER_STEP`` this run's method costs like (the first that its name starts with)."""
        return next(name for name in SECONDS_PER_STEP if self.method.startswith(name))

    @property
    def cost(self) -> float:
        """An estimate of this run's seconds on one core (``SECONDS_PER_STEP``), to order and to plan the grid."""
        per_step = SECONDS_PER_STEP[self.family]
        if self.env == "ArmButton" and self.method != "ppo-gt":
            per_step += ARM_RENDER_SECONDS_PER_STEP
        pretrain = DECOUPLED_PRETRAIN_SECONDS if self.family == "decoupled" else 0
        return self.steps * per_step * self.intensity_factor + pretrain

    @property
    def intensity_factor(self) -> float:
        """How much more than the paper's 4 epochs x 4 minibatches an update costs: about a fifth of a pixel run is
        the rollout, the rest grows with the epochs and a little with the minibatch count (measured on pixel PPO)."""
        config = dict(self.config)
        epochs, minibatches = config.get("n_epochs", 4), config.get("n_minibatches", 4)
        return 0.2 + 0.8 * epochs / 4 * (1 + (minibatches - 4) / 100)

    def command(self) -> str:
        """The ``python -m poar_lite train`` command that trains this run alone."""
        config = dict(self.config)
        env_kwargs = self.overrides["env_kwargs"]
        config.pop("env_kwargs", None)
        args = ["python", "-m", "poar_lite", "train", "--env", self.env_id, "--method", self.method,
                "--steps", str(self.steps), "--seed", str(self.seed), "--run-dir", f"runs/grid/{self.key}"]
        if config:
            args += ["--config", json.dumps(config, sort_keys=True)]
        if env_kwargs:
            args += ["--env-kwargs", json.dumps(env_kwargs, sort_keys=True)]
        return shlex.join(args)
