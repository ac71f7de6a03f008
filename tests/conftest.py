import os

# headless MuJoCo before anything imports it (the arm env sets this too; tests may import mujoco first)
os.environ.setdefault("MUJOCO_GL", "egl")

import poar_lite  # noqa: E402,F401  (registers the environments)

import torch  # noqa: E402

# pytest runs on 2 workers over 2 cores, and these networks are tiny: one thread each avoids
# the threads of the two workers fighting over the cores (which made tests several times slower)
torch.set_num_threads(1)
