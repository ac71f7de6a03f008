"""poar_lite: POAR (policy optimization with online abstract state representation learning), rebuilt to be read.

Importing the package registers the three robot environments with Gymnasium
(``poar_lite/MobileRobot-v0``, ``poar_lite/OmniRobotCircle-v0``, ``poar_lite/ArmButton-v0``).
"""
from . import envs  # noqa: F401  (registers the environments)

__version__ = "0.1.0"
