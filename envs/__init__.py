"""The robot environments, installed as ``poar_lite.envs`` and registered with Gymnasium on import."""
from gymnasium.envs.registration import register, registry

MAX_EPISODE_STEPS = 250

_ENTRY_POINTS = {
    "poar_lite/MobileRobot-v0": "poar_lite.envs.mobile_robot:MobileRobotEnv",
    "poar_lite/OmniRobotCircle-v0": "poar_lite.envs.omni_robot:OmniRobotCircleEnv",
    "poar_lite/ArmButton-v0": "poar_lite.envs.arm_button:ArmButtonEnv",
}
ENV_IDS = tuple(_ENTRY_POINTS)

for _env_id, _entry in _ENTRY_POINTS.items():
    if _env_id not in registry:
        register(id=_env_id, entry_point=_entry, max_episode_steps=MAX_EPISODE_STEPS)
