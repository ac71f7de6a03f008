"""Training speed: own PPO against Stable-Baselines3 PPO (same CNN, same hyperparameters, same env), and POAR.

Run: ``python -m poar_lite.bench_rl [--steps 16384] [--env poar_lite/MobileRobot-v0]`` (needs
``pip install stable-baselines3``; without it the SB3 row is skipped). Every learner first trains one rollout to
warm up, then is timed over ``--steps`` environment steps; the ratios are computed within this one run, on the
same machine. A benchmark, not a test.

Same network: SB3's ``NatureCNN`` (32 8x8/4, 64 4x4/2, 64 3x3/1, linear to 256) with one hidden layer of 64 in each
head, as our PixelEncoder (state_dim 256) with ``head_hidden=(64,)``. Same settings: 8 envs x 128 steps, 4 epochs of
4 minibatches, lr 2.5e-4, clip 0.2, entropy 0.01, value 0.5, gradient norm 0.5.
"""
from __future__ import annotations

import argparse
import time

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


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="poar_lite/MobileRobot-v0")
    parser.add_argument("--steps", type=int, default=16384)
    args = parser.parse_args(argv)
    ppo = _time_ours(PPO, PPOConfig(), args.env, args.steps)
    poar = _time_ours(POAR, POARConfig(), args.env, args.steps)
    sb3 = _time_sb3(args.env, args.steps)
    print(f"{'learner':34s} steps/s")
    print(f"{'poar_lite PPO (pixels)':34s} {ppo:8.0f}")
    if sb3 is not None:
        print(f"{'Stable-Baselines3 PPO (pixels)':34s} {sb3:8.0f}")
    print(f"{'poar_lite POAR (default layout)':34s} {poar:8.0f}")
    if sb3 is not None:
        print(f"own PPO / SB3 PPO = {ppo / sb3:.2f}")
    print(f"POAR / own PPO   = {poar / ppo:.2f}")


if __name__ == "__main__":
    main()
