"""How far each of POAR's two optimizers moves the encoder phi, at alpha = 0, 0.001 and 1.

Trains POAR-split on MobileRobot with a fixed target, from 64x64 pixels, towards 100k steps (so the learning-rate
schedules are those of a 100k-step run), the default config otherwise, with the original decaying lr2 and with a
constant one. For ``--updates`` PPO updates after ``--skip`` unmeasured ones it records, per update, how far phi's
parameters move because of optimizer 1's steps (Adam on PPO's loss, alpha times the RL gradient on phi) and because
of optimizer 2's (Adam on the priors' loss, lr2): each optimizer's changes of phi summed over the update's minibatch
steps, the norm of that sum divided by the norm of phi at the start of the update. Step hooks on the two optimizers
copy phi before and after each ``step``; they read the parameters and change nothing. Prints the mean over the
measured updates for each alpha and schedule::

    python -m poar_lite.bench.alpha                                 # updates 1-6, both schedules: ~3.5 min on a core
    python -m poar_lite.bench.alpha --skip 20 --schedules original   # updates 21-26: ~10 min on a core

Notebook 06 (section 3) keeps what they measured.
"""
from __future__ import annotations

import argparse

import numpy as np
import torch

from ..experiments.methods import make_model

ENV = "poar_lite/MobileRobot-v0"


class PhiMoves:
    """Step hooks on a POAR model's two optimizers; ``take()`` returns, per optimizer, the norm of the change of phi
    that its steps made since the last ``take()``, relative to phi's norm then."""

    def __init__(self, model):
        self.shared = model.shared
        self.names = list(model.optimizers)
        self.start = self.flat()
        self.moved = {name: torch.zeros_like(self.start) for name in self.names}
        for name, optimizer in model.optimizers.items():
            optimizer.register_step_pre_hook(lambda opt, args, kwargs: setattr(self, "before", self.flat()))
            optimizer.register_step_post_hook(lambda opt, args, kwargs, name=name: self.moved[name].add_(
                self.flat() - self.before))

    def flat(self) -> torch.Tensor:
        return torch.cat([p.detach().reshape(-1) for p in self.shared]).double()

    def take(self) -> dict[str, float]:
        moved = {name: (self.moved[name].norm() / self.start.norm()).item() for name in self.names}
        self.start = self.flat()
        for change in self.moved.values():
            change.zero_()
        return moved


def measure(alpha: float, schedule: str, updates: int = 6, skip: int = 0, steps: int = 100_000, seed: int = 0,
            **overrides) -> list[dict[str, float]]:
    """Per measured update, ``{"rl": ..., "srl": ...}``: phi's relative change from optimizer 1 and optimizer 2."""
    env_kwargs = {"random_target": False, **overrides.pop("env_kwargs", {})}
    overrides = {"checkpoint_every": 0, **overrides}
    model = make_model("poar-split", ENV, alpha=alpha, srl_schedule=schedule, seed=seed, env_kwargs=env_kwargs,
                       **overrides)
    hooks, rows = PhiMoves(model), []

    def callback(model):
        moved = hooks.take()
        if model.update > skip:
            rows.append(moved)
        return model.update < skip + updates

    model.learn(steps, callback=callback)
    return rows


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(prog="python -m poar_lite.bench.alpha", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--alphas", type=float, nargs="+", default=[0.0, 0.001, 1.0])
    parser.add_argument("--schedules", nargs="+", default=["original", "constant"])
    parser.add_argument("--updates", type=int, default=6, help="updates measured")
    parser.add_argument("--skip", type=int, default=0, help="updates trained before the measured ones")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    print(f"POAR-split, {ENV} fixed target, 64x64 pixels, towards 100k steps; updates {args.skip + 1}-"
          f"{args.skip + args.updates}, mean per update of |change of phi| / |phi|")
    print("| alpha | lr2 schedule | optimizer 1 (RL) | optimizer 2 (SRL) | 1 / 2 |\n|---|---|---|---|---|")
    for schedule in args.schedules:
        for alpha in args.alphas:
            rows = measure(alpha, schedule, args.updates, args.skip)
            rl, srl = (float(np.mean([row[name] for row in rows])) for name in ("rl", "srl"))
            print(f"| {alpha:g} | {schedule} | {rl:.2e} | {srl:.2e} | {rl / srl:.3f} |", flush=True)


if __name__ == "__main__":
    main()
