"""``poar_lite/ArmButton-v0``: a MuJoCo arm presses a button on a table.

The arm has three joints (base yaw, shoulder pitch, elbow pitch) and a yellow ball as its end
effector (the "tip"). A red button lies on the dark table. The agent moves the tip in Cartesian
steps of ``move_step`` metres (3 cm by default):

======  ======  ==========================
action  move    note
======  ======  ==========================
0       +x      away from the arm's base
1       -x      towards the base
2       +y      to the arm's left
3       -y      to the arm's right
4       +z      up
5       -z      down (over the button: press)
======  ======  ==========================

**Workspace.** The tip's set point lives on a lattice of points ``move_step`` apart inside the box
x in [0.20, 0.50], y in [-0.21, 0.21], z in [0.041, 0.251] (11 x 15 x 8 points at 3 cm). The
lowest layer, z = 0.041, is where the tip ball rests on the button's top. A move that would leave
the box is refused: the arm holds its pose and the move is a *bump*, except ``-z`` on the lowest
layer over the button, which is pushing the button and not a bump.

**Moving the arm.** Each action shifts the set point, a few iterations of damped-least-squares
inverse kinematics (``mujoco.mj_jacSite``) turn it into joint angles, and position servos drive the
joints there during 50 physics steps (0.1 s). Gravity is compensated, so the tip settles within
about 0.5 mm of its set point. Everything is deterministic.

**Reward** per step, with ``d`` the distance from the tip to the press point (the button's centre
in x, y at the lowest layer's height) before and after the step::

    r = 1[pressed] - 1[bumped] + 0.1 * (d_before - d_after) / move_step

where *pressed* means the tip is within the button's radius (3.5 cm) in x, y and on the lowest
layer (z <= 0.041 + move_step / 2). The last term is potential-based shaping (Ng et al. 1999):
at most +-0.1 a step, it sums to ``0.1 * (d_0 - d_T) / move_step`` over an episode, so it cannot
change which policy is best (exactly so without discounting; nearly so at PPO's gamma = 0.99).
It is there because the sparse reward is rarely hit in 3D: only one to six of the ~1300
lattice points press the button, and a random policy spends hardly any of its 250 steps there
(and bumps far more often), so without shaping PPO would hardly ever see a +1 to learn from.

**Ground truth** (``info["ground_truth"]``), ``float32``: ``[ee_x, ee_y, ee_z, button_x, button_y, button_z]`` in
metres; the first three are the robot.

**State observation** (``obs_mode="state"``, the ground-truth PPO baseline's input): the same six numbers mapped
affinely to [-1, 1] over the workspace (the box plus a 5 cm margin for the tip; the button's height over [0, 5 cm]),
unless ``scale_state=False``. In metres one step of the tip changes an input by 0.03 and the whole workspace spans
less than 0.5, where the 2-D robots' coordinates span several units: a small tanh MLP then barely tells
neighbouring cells apart, and PPO, ours and Stable-Baselines3's alike, does not learn the task in 300k steps
(``python -m poar_lite.bench.arm`` measures both scales). The rescaling changes nothing else: same task, same
information, same pixels.

**Pixels.** A fixed camera looks down at the workspace at an angle. A dark disc drawn straight
below the tip (a "shadow"; real shadows are switched off for speed) gives its x, y on the table,
and the tip's height above the disc gives z. The button turns green while pressed.
"""
from __future__ import annotations

import os

from .gl import choose_mujoco_gl  # noqa: E402

choose_mujoco_gl()  # EGL on a headless Linux box, MuJoCo's default elsewhere; before mujoco loads
# Mesa's software renderer (llvmpipe): tiny frames draw faster in the calling thread than handed to worker
# threads, and that leaves the other cores to other processes. No effect on GPUs.
os.environ.setdefault("LP_NUM_THREADS", "0")

from pathlib import Path  # noqa: E402

import gymnasium as gym  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from ..common.checks import check_bool, check_point, check_positive  # noqa: E402
from .base import RobotEnv  # noqa: E402

XML_PATH = Path(__file__).with_name("assets") / "arm_button.xml"
MOVE_STEP = 0.03  # default step of the tip, metres
BOX_LOW = np.array([0.20, -0.21, 0.041])  # the workspace box the tip's set point stays in
BOX_HIGH = np.array([0.50, 0.21, 0.251])
PRESS_Z = BOX_LOW[2]  # the tip's height when it rests on the button
BUTTON_RADIUS = 0.035  # must exceed move_step / sqrt(2), so a lattice point always lies on the button
BUTTON_Z = 0.008  # height of the button's centre (it is 1.6 cm tall)
DEFAULT_BUTTON_POS = (0.35, 0.10)
# one row per action: which lattice axis moves, and which way
ACTION_DELTAS = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]])
PRESS_ACTION = 5
N_SUBSTEPS = 50  # physics steps of 2 ms per action: 0.1 s for the servos to settle
IK_ITERATIONS, IK_DAMPING, IK_TOLERANCE = 20, 0.05, 1e-4
HOME_QPOS = np.array([0.0, 0.5, 1.8])  # a bent "elbow up" pose to start the IK from at reset
# the camera (see fovy in the XML): in front of the arm on its right, 55 degrees above the table
CAMERA = dict(lookat=(0.35, 0.0, 0.12), distance=1.35, azimuth=125.0, elevation=-55.0)
BUTTON_RGBA = np.array([0.95, 0.10, 0.10, 1.0])
PRESSED_RGBA = np.array([0.10, 0.95, 0.20, 1.0])


def _lattice(move_step: float):
    """Lowest lattice point and number of points per axis (x and y centred in the box)."""
    count = np.floor((BOX_HIGH - BOX_LOW) / move_step + 1e-9).astype(int) + 1
    low = (BOX_LOW + BOX_HIGH) / 2 - (count - 1) * move_step / 2
    low[2] = PRESS_Z  # the bottom layer is always the press height
    return low.round(9), count


class ArmButtonEnv(RobotEnv):
    """Press the button with a 3-DOF arm. See the module docstring for actions and reward."""

    metadata = {**RobotEnv.metadata, "render_fps": 10}  # one action = 0.1 s
    ground_truth_names = ("ee_x", "ee_y", "ee_z", "button_x", "button_y", "button_z")
    robot_slice = slice(0, 3)
    target_slice = slice(3, 6)
    min_image_size = 32

    def __init__(self, obs_mode="pixels", image_size=64, render_mode=None, human_size=256,
                 random_button=True, button_pos=DEFAULT_BUTTON_POS, random_start=True,
                 move_step=MOVE_STEP, scale_state=True):
        self.move_step = check_positive("move_step", move_step)
        if not 0.01 <= self.move_step <= 0.045:
            raise ValueError(f"move_step={move_step} is out of range; it must be in [0.01, 0.045] metres "
                             f"(finer is slow to learn; coarser could step over the 3.5 cm button)")
        self._low, self._count = _lattice(self.move_step)
        self._high = self._low + (self._count - 1) * self.move_step
        self.random_button = check_bool("random_button", random_button)
        self.random_start = check_bool("random_start", random_start)
        # the button's centre must lie within the lattice's x-y extent: then it is reachable
        self.button_pos = check_point("button_pos", button_pos, self._low[:2], self._high[:2])
        margin = 0.05  # the tip may stray a little off its set point
        state_low = [*(self._low[:2] - margin), 0.0, *self._low[:2], 0.0]
        state_high = [*(self._high + margin), *self._high[:2], 0.05]
        self.scale_state = check_bool("scale_state", scale_state)
        self.state_low, self.state_high = np.array(state_low), np.array(state_high)
        if self.scale_state:
            state_low, state_high = -np.ones(6), np.ones(6)
        self._setup_spaces(obs_mode, image_size, render_mode, human_size, state_low, state_high)
        self.action_space = gym.spaces.Discrete(len(ACTION_DELTAS))

        self.model = mujoco.MjModel.from_xml_path(str(XML_PATH))
        self.model.vis.quality.shadowsize = 0  # shadows and anti-aliasing: most of a frame's cost in software GL
        self.model.vis.quality.offsamples = 0
        self.data = mujoco.MjData(self.model)
        self._ik_data = mujoco.MjData(self.model)  # scratch copy, so IK never disturbs the simulation
        self._tip = self.model.site("tip").id
        self._button_mocap = self.model.body("button").mocapid[0]
        self._shadow_mocap = self.model.body("tip_shadow").mocapid[0]
        self._button_geom = self.model.geom("button").id
        self._jac = np.zeros((3, self.model.nv))
        self._camera = mujoco.MjvCamera()
        for key, value in CAMERA.items():
            setattr(self._camera, key, value)
        self._renderers: dict[int, mujoco.Renderer] = {}
        self._cell = np.zeros(3, dtype=int)  # lattice indices of the tip's set point
        self._q_goal = HOME_QPOS.copy()  # joint angles the servos are driving to

    # -- kinematics ------------------------------------------------------------------------------
    def _set_point(self) -> np.ndarray:
        return self._low + self._cell * self.move_step

    def _inverse_kinematics(self, target, q, iterations=IK_ITERATIONS) -> np.ndarray:
        """Damped least squares: dq = J^T (J J^T + lambda^2 I)^-1 (target - tip), repeated.

        The damping keeps steps small near singular poses (arm stretched out or folded)."""
        d, lo, hi = self._ik_data, self.model.jnt_range[:, 0], self.model.jnt_range[:, 1]
        for _ in range(iterations):
            d.qpos[:] = q
            mujoco.mj_kinematics(self.model, d)
            mujoco.mj_comPos(self.model, d)  # mj_jacSite needs both
            error = target - d.site_xpos[self._tip]
            if np.linalg.norm(error) < IK_TOLERANCE:
                break
            mujoco.mj_jacSite(self.model, d, self._jac, None, self._tip)
            jjt = self._jac @ self._jac.T + IK_DAMPING**2 * np.eye(3)
            q = np.clip(q + self._jac.T @ np.linalg.solve(jjt, error), lo, hi)
        return q

    def _update_positions(self):
        """Recompute positions (mj_step leaves them one substep old) and put the shadow under the tip."""
        mujoco.mj_kinematics(self.model, self.data)
        tip, button = self.data.site_xpos[self._tip], self.data.mocap_pos[self._button_mocap]
        on_button = np.hypot(*(tip[:2] - button[:2])) <= BUTTON_RADIUS  # then cast it on the button's top
        self.data.mocap_pos[self._shadow_mocap] = (tip[0], tip[1], 2 * BUTTON_Z + 0.001 if on_button else 0.001)
        mujoco.mj_forward(self.model, self.data)  # also places the light, which mj_kinematics skips

    def _distance(self) -> float:
        press_point = np.array([*self.data.mocap_pos[self._button_mocap][:2], PRESS_Z])
        return float(np.linalg.norm(self.data.site_xpos[self._tip] - press_point))

    def _pressed(self) -> bool:
        tip, button = self.data.site_xpos[self._tip], self.data.mocap_pos[self._button_mocap]
        over = np.hypot(*(tip[:2] - button[:2])) <= BUTTON_RADIUS
        return bool(over and tip[2] <= PRESS_Z + self.move_step / 2)

    # -- Gymnasium API ---------------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)  # seeds self.np_random, the only randomness used
        rng = self.np_random
        button = rng.uniform(self._low[:2], self._high[:2]) if self.random_button else self.button_pos
        while True:  # a start cell not already on the button
            if self.random_start:
                cell = rng.integers(0, self._count)
            else:
                cell = np.array([self._count[0] // 2, self._count[1] // 2, self._count[2] - 1])
            point = self._low + cell * self.move_step
            if cell[2] > 0 or np.hypot(*(point[:2] - button)) > BUTTON_RADIUS:
                break
        self._cell = cell
        mujoco.mj_resetData(self.model, self.data)
        self.data.mocap_pos[self._button_mocap] = (button[0], button[1], BUTTON_Z)
        # start at rest exactly at the IK solution (many iterations: HOME_QPOS may be far away)
        self._q_goal = self._inverse_kinematics(self._set_point(), HOME_QPOS.copy(), iterations=200)
        self.data.qpos[:] = self._q_goal
        self.data.ctrl[:] = self._q_goal
        self._update_positions()
        return self._observation(), self._info(pressed=self._pressed(), bumped=False)

    def step(self, action):
        if not self.action_space.contains(action):
            raise ValueError(f"action={action!r} is not in {self.action_space}")
        d_before = self._distance()
        cell = self._cell + ACTION_DELTAS[int(action)]
        blocked = bool(np.any(cell < 0) or np.any(cell >= self._count))
        if not blocked:
            self._cell = cell
            self._q_goal = self._inverse_kinematics(self._set_point(), self._q_goal)
        self.data.ctrl[:] = self._q_goal
        for _ in range(N_SUBSTEPS):  # time passes even when the arm holds its pose
            mujoco.mj_step(self.model, self.data)
        self._update_positions()
        pressed = self._pressed()
        bumped = blocked and not (pressed and int(action) == PRESS_ACTION)
        shaping = 0.1 * (d_before - self._distance()) / self.move_step
        reward = float(pressed) - float(bumped) + shaping
        info = self._info(pressed=pressed, bumped=bumped)
        return self._observation(), float(reward), False, False, info

    def _world_state(self) -> dict:
        # MuJoCo's "integration state": time, qpos, qvel, controls, mocap bodies, solver warm start
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        physics = np.empty(mujoco.mj_stateSize(self.model, spec))
        mujoco.mj_getState(self.model, self.data, physics, spec)
        return {"physics": physics.tolist(), "cell": self._cell.tolist(), "q_goal": self._q_goal.tolist()}

    def _set_world_state(self, state: dict) -> None:
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        mujoco.mj_setState(self.model, self.data, np.asarray(state["physics"], dtype=np.float64), spec)
        self._cell = np.asarray(state["cell"], dtype=int)
        self._q_goal = np.asarray(state["q_goal"], dtype=np.float64)
        self._update_positions()

    # -- what RobotEnv asks for ------------------------------------------------------------------
    def _ground_truth(self) -> np.ndarray:
        tip, button = self.data.site_xpos[self._tip], self.data.mocap_pos[self._button_mocap]
        return np.concatenate([tip, button]).astype(np.float32)

    def _state_observation(self) -> np.ndarray:
        truth = self._ground_truth()
        if not self.scale_state:
            return truth
        return (2 * (truth - self.state_low) / (self.state_high - self.state_low) - 1).astype(np.float32)

    def _draw(self, size: int) -> np.ndarray:
        renderer = self._renderers.get(size)
        if renderer is None:  # one renderer (and GL context) per picture size, made on first use
            self.model.vis.global_.offwidth = size  # the offscreen buffer just fits the picture
            self.model.vis.global_.offheight = size
            try:
                renderer = self._renderers[size] = mujoco.Renderer(self.model, size, size)
            except Exception as error:  # no OpenGL context could be made (no EGL/OSMesa, no display)
                raise RuntimeError(
                    f"ArmButton-v0 cannot render: MuJoCo could not make an OpenGL context with "
                    f"MUJOCO_GL={os.environ.get('MUJOCO_GL', '(its default)')} ({type(error).__name__}: {error}). "
                    "On Linux without a display install EGL (Debian: libegl1 libgl1) or set MUJOCO_GL=osmesa; "
                    "obs_mode='state' needs no rendering. The 2-D environments do not use OpenGL.") from None
        self.model.geom_rgba[self._button_geom] = PRESSED_RGBA if self._pressed() else BUTTON_RGBA
        renderer.update_scene(self.data, camera=self._camera)
        return renderer.render()

    def close(self):
        for renderer in self._renderers.values():
            renderer.close()
        self._renderers.clear()
        super().close()


def expert_action(ground_truth: np.ndarray, move_step: float = MOVE_STEP) -> int:
    """Scripted expert from the ground truth alone: get over the button, then go down and push.

    Over the button means within half a step plus 1.5 mm on both x and y: the nearest lattice
    point is within half a step, and the 1.5 mm absorbs the servos' sub-millimetre error (so the
    expert never dithers between two points). That puts the tip at most sqrt(2) * 1.65 cm = 2.3 cm
    from the centre at 3 cm steps (3.4 cm at the largest, 4.5 cm), inside the 3.5 cm radius."""
    tip, button = np.asarray(ground_truth[:3]), np.asarray(ground_truth[3:6])
    error = button[:2] - tip[:2]
    axis = int(np.argmax(np.abs(error)))
    if abs(error[axis]) > 0.5 * move_step + 0.0015:
        return 2 * axis + (0 if error[axis] > 0 else 1)  # 0/1: +-x, 2/3: +-y
    return PRESS_ACTION
