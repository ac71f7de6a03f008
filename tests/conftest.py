import os

# headless MuJoCo before anything imports it (the arm env sets this too; tests may import mujoco first)
os.environ.setdefault("MUJOCO_GL", "egl")

import poar_lite  # noqa: E402,F401  (registers the environments)
