"""Training speed: own PPO against Stable-Baselines3 PPO (same CNN, same hyperparameters, same env), and POAR.

Run: ``python -m poar_lite.bench_rl [--steps 16384] [--repeats 3] [--env poar_lite/MobileRobot-v0] [--no-bf16]``
(needs ``pip install stable-baselines3``; without it the SB3 row is skipped). Our learners are timed in float32
and with ``precision="bfloat16"`` (the pixel networks under CPU autocast; SB3 has no such switch, so its row is
float32). Every learner first trains one rollout to warm up, then is timed over ``--steps`` environment steps; the
learners take turns, ``--repeats`` rounds, and the ratios are computed within each round and reported as the median
(a shared 2-core machine drifts by 10-30% between minutes, more than the differences measured). A benchmark, not a
test.

Same network: SB3's ``NatureCNN`` (32 8x8/4, 64 4x4/2, 64 3x3/1, linear to 256) with one hidden layer of 64 in each
head, as our PixelEncoder (state_dim 256) with ``head_hidden=(64,)``. Same settings: 8 envs x 128 steps, 4 epochs of
4 minibatches, lr 2.5e-4, clip 0.2, entropy 0.01, value 0.5, gradient norm 0.5.
"""
from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from .poar import POAR, POARConfig
from .ppo import PPO, PPOConfig


def _time_ours(cls, config, env_id: str, steps: int) -> float:
    model = cls(env_id, config)
    marks = {}
    # the clock starts after the first update (warm-up: allocations, first kernels)
    model.learn(config.batch_size + steps, callback=lambda m: marks.setdefault(m.update, time.perf_counter()))
    return (model.global_step - config.batch_size) / (time.perf_counter() - marks[1])


def _time_sb3(env_id: str, steps: int) -> float | None:
    try:
        from stable_baselines3 import PPO as SB3PPO
        from stable_baselines3.common.env_util import make_vec_env
    except ImportError:
        return None
    envs = make_vec_env(env_id, n_envs=8, seed=0)
    model = SB3PPO("CnnPolicy", envs, n_steps=128, batch_size=256, n_epochs=4, learning_rate=2.5e-4, gamma=0.99,
                   gae_lambda=0.95, clip_range=0.2, ent_coef=0.01, vf_coef=0.5, max_grad_norm=0.5, seed=0,
                   policy_kwargs={"net_arch": {"pi": [64], "vf": [64]}, "features_extractor_kwargs":
                                  {"features_dim": 256}}, device="cpu", verbose=0)
    model.learn(1024)
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - start)


#: our learners: key -> (what the table calls it, class, config); each also runs in bfloat16 unless --no-bf16
OURS = {
    "ppo": ("poar_lite PPO (pixels)", PPO, PPOConfig()),
    "poar": ("poar_lite POAR (default layout)", POAR, POARConfig()),
    # alpha = 0: one backward pass through phi serves both optimizers (the RL loss stops at the state), the cost
    # floor of POAR's two-optimizer step; alpha > 0 needs the encoder's backward twice (poar.py)
    "poar_alpha0": ("poar_lite POAR, alpha = 0", POAR, POARConfig(alpha=0.0)),
}
RATIOS = {"own PPO / SB3 PPO": ("ppo", "sb3"), "POAR / own PPO": ("poar", "ppo"),
          "POAR alpha=0 / own PPO": ("poar_alpha0", "ppo"),
          "own PPO bf16 / SB3 PPO": ("ppo_bf16", "sb3"), "POAR bf16 / own PPO bf16": ("poar_bf16", "ppo_bf16")}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="poar_lite/MobileRobot-v0")
    parser.add_argument("--steps", type=int, default=16384)
    parser.add_argument("--repeats", type=int, default=3,
                        help="rounds of all learners, interleaved so that a slow spell of the machine hits all")
    parser.add_argument("--no-bf16", action="store_true", help="skip the bfloat16 rows (slow on CPUs without "
                        "bfloat16 units)")
    args = parser.parse_args(argv)
    names = {"sb3": "Stable-Baselines3 PPO (pixels)"}
    rounds = []
    for _ in range(args.repeats):
        times = {}
        for key, (name, cls, config) in OURS.items():
            names[key] = name
            times[key] = _time_ours(cls, config, args.env, args.steps)
            if not args.no_bf16 and key != "poar_alpha0":
                names[key + "_bf16"] = name + ", bfloat16"
                times[key + "_bf16"] = _time_ours(cls, dataclasses.replace(config, precision="bfloat16"),
                                                  args.env, args.steps)
        times["sb3"] = _time_sb3(args.env, args.steps)
        rounds.append(times)
    print(f"{'learner':40s} steps/s (median of {args.repeats}; each round)")
    for key, name in names.items():
        values = [r[key] for r in rounds if r.get(key) is not None]
        if values:
            print(f"{name:40s} {np.median(values):8.0f}   {', '.join(f'{v:.0f}' for v in values)}")
    for label, (top, bottom) in RATIOS.items():
        values = [r[top] / r[bottom] for r in rounds if r.get(top) is not None and r.get(bottom) is not None]
        if values:  # ratio within each round, then the median: both sides of a ratio ran minutes apart at most
            print(f"{label:26s} = {np.median(values):.2f}   ({', '.join(f'{v:.2f}' for v in values)})")


if __name__ == "__main__":
    main()
