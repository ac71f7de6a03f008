"""What one PPO update costs at each of the sweep's update shapes (epochs x minibatches), measured side by side.

Run: ``python -m poar_lite.bench.update_cost [--out data/results/update_costs.json]``. The sweep's pick
(``experiments/tiers.py``) takes the cheapest setting that learns within a few percent of the best, and the grid's
own wall times cannot say which is cheapest: they change with whatever else shares the machine. Here every shape of
a method is timed in one process, one torch thread, round-robin for ``--rounds`` rounds (so a change of load hits
every shape alike), and the median seconds per update is kept. The learning rate does not change the cost.
"""
from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np
import torch

from ..experiments.methods import make_model
from ..experiments.sweep import GT_GRID, PIXEL_GRID

METHODS = {"ppo-gt": GT_GRID, "ppo-pixels": PIXEL_GRID}
ENV = "poar_lite/MobileRobot-v0"


def shapes(grid) -> list[tuple[int, int]]:
    return sorted({tuple(setting[:2]) for setting in grid})


def seconds_per_update(method: str, n_epochs: int, n_minibatches: int, updates: int, seed: int = 0) -> float:
    """Mean wall seconds of ``updates`` updates (rollout and optimisation) after one warm-up update."""
    model = make_model(method, ENV, seed=seed, n_epochs=n_epochs, n_minibatches=n_minibatches, checkpoint_every=0,
                       env_kwargs={"random_target": False})
    times = []
    model.learn((updates + 1) * model.config.batch_size,
                callback=lambda m: times.append(time.perf_counter()) or True)
    return float(np.mean(np.diff(times)))


def measure(methods=None, updates: int = 3, rounds: int = 3) -> dict:
    """``{method: {"EpochsxMinibatches": median seconds per update}}``, every shape timed once per round;
    ``methods``: ``{method: grid}`` (default ``METHODS``)."""
    samples = {method: {shape: [] for shape in shapes(grid)} for method, grid in (methods or METHODS).items()}
    for _ in range(rounds):
        for method, by_shape in samples.items():
            for shape in by_shape:
                by_shape[shape].append(seconds_per_update(method, *shape, updates=updates))
    return {method: {f"{e}x{m}": float(np.median(values)) for (e, m), values in by_shape.items()}
            for method, by_shape in samples.items()}


def cost_of(costs: dict, method: str, setting) -> float:
    """Seconds per update of ``setting`` (epochs, minibatches, lr) from a ``measure`` table."""
    return costs[method][f"{setting[0]}x{setting[1]}"]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m poar_lite.bench.update_cost", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--updates", type=int, default=3, help="updates timed per shape and round")
    parser.add_argument("--rounds", type=int, default=3, help="round-robin rounds (the median is kept)")
    parser.add_argument("--method", action="append", choices=list(METHODS),
                        help="only this method's shapes (repeatable; default: all); --out keeps the others' rows")
    parser.add_argument("--out", help="write the table as JSON here (e.g. data/results/update_costs.json)")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    chosen = {method: METHODS[method] for method in args.method or METHODS}
    costs = measure(chosen, updates=args.updates, rounds=args.rounds)
    for method, by_shape in costs.items():
        base = by_shape.get("4x4", min(by_shape.values()))
        print(f"{method}: " + ", ".join(f"{shape} {s:.2f} s ({s / base:.2f}x)" for shape, s in by_shape.items()))
    if args.out:
        out = Path(args.out)
        record = json.loads(out.read_text()) if out.is_file() else {"seconds_per_update": {}, "commands": {}}
        for method in costs:
            record["seconds_per_update"][method] = costs[method]
            record["commands"][method] = (f"python -m poar_lite.bench.update_cost --method {method} --updates "
                                          f"{args.updates} --rounds {args.rounds} --out {args.out}")
        record.update(machine=platform.processor() or platform.machine(), torch_threads=1,
                      note="median over rounds; each round times every shape of a method once, in turn")
        out.write_text(json.dumps(record, indent=2))
        print(f"written to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
