"""Plumbing shared by the three robot environments.

A subclass describes its world (``_ground_truth``, ``_draw``, ``reset``/``step``); this base turns that
into the two observation modes and the render for people:

* ``obs_mode="pixels"``: ``uint8`` array ``(image_size, image_size, 3)``, what the encoder sees;
* ``obs_mode="state"``: the ground-truth coordinates as ``float32``, for the ground-truth PPO baseline (the arm
  gives them rescaled to [-1, 1]: see ``ArmButtonEnv``);
* ``render_mode="rgb_array"``: ``render()`` returns a larger picture (``human_size`` pixels a side).

The ground truth is always in ``info["ground_truth"]`` whatever the observation mode, so
metrics such as GTC can compare learned states with it.
"""
from __future__ import annotations

import gymnasium as gym
import numpy as np

from ..common.checks import check_choice, check_int

OBS_MODES = ("pixels", "state")


class RobotEnv(gym.Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    #: names of the entries of the ground-truth vector, set by each subclass
    ground_truth_names: tuple[str, ...] = ()
    #: which entries are the robot's own position (the slice the domain-resemblance prior uses)
    robot_slice: slice = slice(0, 2)
    #: which entries are the goal's position (target or button)
    target_slice: slice = slice(2, 4)
    #: smallest pixel observation a subclass can draw legibly
    min_image_size: int = 16

    def _setup_spaces(self, obs_mode, image_size, render_mode, human_size, state_low, state_high):
        self.obs_mode = check_choice("obs_mode", obs_mode, OBS_MODES)
        self.image_size = check_int("image_size", image_size, self.min_image_size, 1024)
        self.human_size = check_int("human_size", human_size, self.min_image_size, 2048)
        if render_mode is not None:
            check_choice("render_mode", render_mode, self.metadata["render_modes"])
        self.render_mode = render_mode
        if self.obs_mode == "pixels":
            shape = (self.image_size, self.image_size, 3)
            self.observation_space = gym.spaces.Box(0, 255, shape, dtype=np.uint8)
        else:
            self.observation_space = gym.spaces.Box(
                np.asarray(state_low, np.float32), np.asarray(state_high, np.float32), dtype=np.float32
            )

    # -- what a subclass provides -------------------------------------------------------------
    def _ground_truth(self) -> np.ndarray:
        """The world's coordinates, ``float32`` of length ``len(ground_truth_names)``."""
        raise NotImplementedError

    def _draw(self, size: int) -> np.ndarray:
        """A picture of the world, ``uint8`` of shape ``(size, size, 3)``."""
        raise NotImplementedError

    def _state_observation(self) -> np.ndarray:
        """What ``obs_mode="state"`` observes: the ground truth itself, unless a subclass rescales it."""
        return self._ground_truth()

    # -- shared --------------------------------------------------------------------------------
    def _observation(self) -> np.ndarray:
        if self.obs_mode == "pixels":
            return self._draw(self.image_size)
        return self._state_observation()

    def _info(self, **extra) -> dict:
        return {"ground_truth": self._ground_truth(), **extra}

    # -- exact save/restore, for resumable training ---------------------------------------------
    def get_state(self) -> dict:
        """The environment's full state as plain Python values (lists, floats, ints), so a training
        checkpoint can hold it without pickles. ``set_state`` puts it back; the next steps then match."""
        return {"rng": self.np_random.bit_generator.state, **self._world_state()}

    def set_state(self, state: dict) -> None:
        self.np_random.bit_generator.state = state["rng"]
        self._set_world_state(state)

    def _world_state(self) -> dict:
        raise NotImplementedError

    def _set_world_state(self, state: dict) -> None:
        raise NotImplementedError

    def render(self):
        if self.render_mode == "rgb_array":
            return self._draw(self.human_size)
        return None
