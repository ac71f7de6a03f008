import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from poar_lite.envs import ENV_IDS, MAX_EPISODE_STEPS
from poar_lite.envs.experts import get_expert, run_episodes


@pytest.mark.parametrize("obs_mode", ["pixels", "state"])
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_check_env(env_id, obs_mode):
    env = gym.make(env_id, obs_mode=obs_mode)
    check_env(env.unwrapped, skip_render_check=False)
    env.close()


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_pixels_state_and_render(env_id):
    env = gym.make(env_id, image_size=48, render_mode="rgb_array", human_size=128)
    obs, info = env.reset(seed=0)
    assert obs.shape == (48, 48, 3) and obs.dtype == np.uint8
    assert obs.std() > 0, "a frame should show something besides the floor"
    gt = info["ground_truth"]
    assert gt.dtype == np.float32 and gt.shape == (len(env.unwrapped.ground_truth_names),)
    assert env.render().shape == (128, 128, 3)
    _, _, _, _, info = env.step(0)
    assert "ground_truth" in info
    state_env = gym.make(env_id, obs_mode="state", **({"scale_state": False} if "Arm" in env_id else {}))
    state_obs, state_info = state_env.reset(seed=0)
    np.testing.assert_array_equal(state_obs, state_info["ground_truth"])
    np.testing.assert_array_equal(state_obs, gt)  # same seed, same world whatever the obs mode


def test_arm_state_observation_is_the_ground_truth_rescaled():
    env = gym.make("poar_lite/ArmButton-v0", obs_mode="state")
    assert env.observation_space.low.min() == -1 and env.observation_space.high.max() == 1
    arm = env.unwrapped
    span = arm.state_high - arm.state_low  # the metre box (with margins) that maps to [-1, 1]
    before, _ = env.reset(seed=3)
    obs, _, _, _, info = env.step(0)  # +x: one lattice step of 3 cm
    np.testing.assert_allclose(obs, 2 * (info["ground_truth"] - arm.state_low) / span - 1, rtol=1e-5, atol=1e-6)
    assert np.all(np.abs(obs) <= 1)
    assert obs[0] - before[0] == pytest.approx(2 * 0.03 / span[0], abs=2e-3)  # 0.15: five times the 0.03 in metres


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_seeded_reset_reproduces_an_episode(env_id):
    def episode(seed):
        env = gym.make(env_id)
        obs, _ = env.reset(seed=seed)
        frames, rewards = [obs], []
        actions = np.random.default_rng(1).integers(env.action_space.n, size=30)
        for action in actions:
            obs, reward, *_ = env.step(int(action))
            frames.append(obs)
            rewards.append(reward)
        return np.stack(frames), np.array(rewards)

    frames_a, rewards_a = episode(7)
    frames_b, rewards_b = episode(7)
    frames_c, _ = episode(8)
    np.testing.assert_array_equal(frames_a, frames_b)
    np.testing.assert_array_equal(rewards_a, rewards_b)
    assert not np.array_equal(frames_a[0], frames_c[0]), "another seed should give another start"


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_episodes_truncate_at_250_steps(env_id):
    env = gym.make(env_id, obs_mode="state")
    env.reset(seed=0)
    for t in range(MAX_EPISODE_STEPS):
        _, reward, terminated, truncated, _ = env.step(env.action_space.sample())
        assert isinstance(reward, float) and terminated is False
        assert truncated is (t == MAX_EPISODE_STEPS - 1)


# expert and random returns over 10 episodes (measured: see the book's environments page, book/environments.md)
RETURN_BANDS = {
    "poar_lite/MobileRobot-v0": {"expert": (235, 250), "random": (-40, 15)},
    "poar_lite/OmniRobotCircle-v0": {"expert": (1800, 2000), "random": (-2500, 0)},
    "poar_lite/ArmButton-v0": {"expert": (150, 250), "random": (-150, 20)},
}


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_expert_and_random_returns(env_id):
    env = gym.make(env_id, obs_mode="state")
    expert = run_episodes(env, "expert", 10, seed=100)
    random = run_episodes(env, "random", 10, seed=100)
    low, high = RETURN_BANDS[env_id]["expert"]
    assert low <= expert.mean() <= high, expert
    low, high = RETURN_BANDS[env_id]["random"]
    assert low <= random.mean() <= high, random
    assert expert.min() > random.max()


def test_fixed_start_and_target():
    env = gym.make("poar_lite/MobileRobot-v0", obs_mode="state", random_start=False, random_target=False,
                   target_pos=(1.0, 3.0))
    first, _ = env.reset(seed=0)
    second, _ = env.reset(seed=1)
    np.testing.assert_allclose(first, [2.0, 2.0, 1.0, 3.0])
    np.testing.assert_array_equal(first, second)


def test_walls_block_and_punish():
    env = gym.make("poar_lite/MobileRobot-v0", obs_mode="state", random_start=False, random_target=False)
    env.reset(seed=0)
    rewards = [env.step(1)[1] for _ in range(12)]  # drive -x from the centre into the left wall
    obs, reward, _, _, info = env.step(1)
    assert reward == -1.0 and info["bumped"]
    assert obs[0] == pytest.approx(0.2, abs=1e-6)  # the robot stayed at the wall
    assert rewards[:9] == [0.0] * 9


def test_circling_reward_forms():
    env = gym.make("poar_lite/OmniRobotCircle-v0").unwrapped
    on_circle = np.array([env.radius, 0.0])
    ten_steps_ago = on_circle - [0.0, 0.5]
    assert env.circling_reward(on_circle, ten_steps_ago, False) == pytest.approx(10 * 0.5)
    assert env.circling_reward(on_circle, on_circle, True) == pytest.approx(-100)
    paper = gym.make("poar_lite/OmniRobotCircle-v0", reward_form="paper").unwrapped
    assert paper.circling_reward(on_circle, ten_steps_ago, False) == pytest.approx(10 * 0.25)
    off = np.array([env.radius + 0.2, 0.0])
    assert paper.circling_reward(off, off - [0, 0.5], False) < env.circling_reward(off, off - [0, 0.5], False)


BAD_ARGUMENTS = [
    ({"obs_mode": "rgb"}, "obs_mode"),
    ({"image_size": 8}, "image_size"),
    ({"image_size": 64.0}, "image_size"),
    ({"image_size": "64"}, "image_size"),
    ({"render_mode": "ansi"}, "render_mode"),
    ({"human_size": 0}, "human_size"),
]


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize("kwargs,field", BAD_ARGUMENTS)
def test_bad_common_arguments_name_the_field(env_id, kwargs, field):
    with pytest.raises((ValueError, TypeError), match=field):
        gym.make(env_id, **kwargs)


@pytest.mark.parametrize(
    "env_id,kwargs,field",
    [
        ("poar_lite/MobileRobot-v0", {"move_step": -0.2}, "move_step"),
        ("poar_lite/MobileRobot-v0", {"reach_radius": 0}, "reach_radius"),
        ("poar_lite/MobileRobot-v0", {"target_pos": (5.0, 1.0)}, "target_pos"),
        ("poar_lite/MobileRobot-v0", {"target_pos": (1.0,)}, "target_pos"),
        ("poar_lite/MobileRobot-v0", {"random_target": "yes"}, "random_target"),
        ("poar_lite/OmniRobotCircle-v0", {"move_step": -0.1}, "move_step"),
        ("poar_lite/OmniRobotCircle-v0", {"radius": 2.0}, "radius"),
        ("poar_lite/OmniRobotCircle-v0", {"history": 0}, "history"),
        ("poar_lite/OmniRobotCircle-v0", {"reward_form": "nice"}, "reward_form"),
    ],
)
def test_bad_specific_arguments_name_the_field(env_id, kwargs, field):
    with pytest.raises((ValueError, TypeError), match=field):
        gym.make(env_id, **kwargs)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_invalid_action_is_refused(env_id):
    env = gym.make(env_id, obs_mode="state")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="action"):
        env.unwrapped.step(env.action_space.n)


def test_unknown_expert():
    with pytest.raises(ValueError, match="env_id"):
        get_expert("CartPole-v1")


@pytest.mark.parametrize(
    "kwargs,field",
    [
        ({"move_step": -0.03}, "move_step"),
        ({"move_step": 0.2}, "move_step"),
        ({"button_pos": (2.0, 0.0)}, "button_pos"),
        ({"random_button": 1}, "random_button"),
    ],
)
def test_bad_arm_arguments_name_the_field(kwargs, field):
    with pytest.raises((ValueError, TypeError), match=field):
        gym.make("poar_lite/ArmButton-v0", **kwargs)


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_get_state_set_state_continues_identically(env_id):
    """Training checkpoints rely on this to resume exactly."""
    env = gym.make(env_id).unwrapped
    env.reset(seed=3)
    for action in [0, 2, 1, 3, 0]:
        env.step(action)
    state = env.get_state()
    actions = np.random.default_rng(0).integers(env.action_space.n, size=20)
    first = [env.step(int(a)) for a in actions]
    other = gym.make(env_id).unwrapped
    other.reset(seed=99)  # somewhere else entirely
    other.set_state(state)
    second = [other.step(int(a)) for a in actions]
    for (obs_a, r_a, *_), (obs_b, r_b, *_) in zip(first, second):
        np.testing.assert_array_equal(obs_a, obs_b)
        assert r_a == r_b
    np.testing.assert_array_equal(env.reset()[0], other.reset()[0])  # the RNG was restored too
