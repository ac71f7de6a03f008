"""The vector env a learner trains on: the one it makes from an id, or a user's own, checked; either way with
Gymnasium's ``RecordEpisodeStatistics`` on top, which keeps each env's running episode return and length."""
from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium.wrappers.vector import RecordEpisodeStatistics, TransformReward

#: finished episodes' returns the statistics keep (the progress bar shows their mean)
RECENT_EPISODES = 20


def make_vec_env(env: str | gym.vector.VectorEnv, n_envs: int, env_kwargs: dict) -> gym.vector.VectorEnv:
    """``n_envs`` copies of ``env`` (an id) in one process, resetting finished episodes in the same step, or a
    given vector env; with episode statistics (``episode_statistics`` finds them)."""
    if isinstance(env, gym.vector.VectorEnv):
        mode = env.metadata.get("autoreset_mode")
        if mode is not None and mode != gym.vector.AutoresetMode.SAME_STEP:
            raise ValueError(
                f"the vector env resets finished episodes in {mode} mode; the rollout needs SAME_STEP (a finished "
                "episode's last observation in info['final_obs']). Make it with gym.make_vec(env_id, num_envs=N, "
                "vector_kwargs={'autoreset_mode': gym.vector.AutoresetMode.SAME_STEP}), or pass the env id")
        return with_episode_statistics(env)
    if not isinstance(env, str):
        raise TypeError(f"env must be a Gymnasium id or a VectorEnv, got {type(env).__name__}")
    return with_episode_statistics(gym.make_vec(
        env, num_envs=n_envs, vectorization_mode="sync",
        vector_kwargs={"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP}, **env_kwargs))


def with_episode_statistics(envs: gym.vector.VectorEnv) -> gym.vector.VectorEnv:
    """``envs`` under ``RecordEpisodeStatistics``, unless one of its wrappers is one already. The rewards are made
    float32 beneath it, as the learners store them: the returns it reports are the sums of the rewards trained on."""
    if episode_statistics(envs) is not None:
        return envs
    as_float32 = TransformReward(envs, lambda rewards: np.asarray(rewards, dtype=np.float32))
    return RecordEpisodeStatistics(as_float32, buffer_length=RECENT_EPISODES)


def episode_statistics(envs: gym.vector.VectorEnv) -> RecordEpisodeStatistics | None:
    """The ``RecordEpisodeStatistics`` wrapper in ``envs``' chain of wrappers, if there is one."""
    while isinstance(envs, gym.vector.VectorWrapper):
        if isinstance(envs, RecordEpisodeStatistics):
            return envs
        envs = envs.env
    return None


def finished_episodes(infos: dict) -> list[tuple[float, int]]:
    """``(return, length)`` of each episode that ended in this step, from the statistics' ``infos["episode"]``."""
    if "_episode" not in infos:
        return []
    stats = infos["episode"]
    return [(float(stats["r"][i]), int(stats["l"][i])) for i in np.flatnonzero(infos["_episode"])]


def sub_envs(envs: gym.vector.VectorEnv) -> list:
    """The single environments of an in-process vector env, beneath its wrappers (``[]`` for one in subprocesses)."""
    return list(getattr(envs.unwrapped, "envs", None) or [])


def env_kwargs_of(envs: gym.vector.VectorEnv) -> dict:
    """The ``gymnasium.make`` arguments a vector env's sub-environments were made with, beyond their registration
    (``{}`` where the vector env does not show them, e.g. one running in subprocesses)."""
    singles = sub_envs(envs)
    spec = getattr(singles[0], "spec", None) if singles else None
    if spec is None:
        return {}
    registered = gym.spec(spec.id)
    kwargs = {k: v for k, v in spec.kwargs.items() if k not in registered.kwargs or registered.kwargs[k] != v}
    if spec.max_episode_steps != registered.max_episode_steps:
        kwargs["max_episode_steps"] = spec.max_episode_steps
    return kwargs
