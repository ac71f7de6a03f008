"""Pymunk world shared by the two 2D robots: a disc that moves in axis-aligned steps inside walls.

The robot is a kinematic pymunk body. A step gives it the velocity that covers one move in one
physics step, integrates, and asks pymunk whether the robot's shape now overlaps a wall; if it
does, the move is undone and reported as a bump (the robot stays where it was).
"""
from __future__ import annotations

import numpy as np
import pymunk

#: action index -> unit move; the same table for both 2D robots
MOVES = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
ACTION_NAMES = ("+x", "-x", "+y", "-y")

_DT = 1.0  # one physics step per move: the robot moves exactly `move_step`


class Arena2D:
    """Robot disc of ``robot_radius`` whose centre must stay inside ``[low, high]^2``."""

    def __init__(self, low: float, high: float, robot_radius: float):
        self.low, self.high = low, high
        self.space = pymunk.Space()
        self.body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.shape = pymunk.Circle(self.body, robot_radius)
        self.space.add(self.body, self.shape)
        # walls sit one radius beyond the allowed centre box (plus a hair, so that a centre
        # landing exactly on the bound after float rounding still counts as inside)
        w0, w1 = low - robot_radius - 1e-9, high + robot_radius + 1e-9
        corners = [(w0, w0), (w1, w0), (w1, w1), (w0, w1)]
        self.walls = [
            pymunk.Segment(self.space.static_body, corners[i], corners[(i + 1) % 4], 0.0) for i in range(4)
        ]
        self.space.add(*self.walls)

    @property
    def position(self) -> np.ndarray:
        return np.array(self.body.position, dtype=np.float64)

    def place(self, xy) -> None:
        self.body.position = (float(xy[0]), float(xy[1]))
        self.body.velocity = (0.0, 0.0)
        self.space.reindex_shapes_for_body(self.body)

    def move(self, delta) -> bool:
        """Try to move by ``delta``; return True if a wall blocked it (the robot is put back)."""
        before = self.body.position
        self.body.velocity = (float(delta[0]) / _DT, float(delta[1]) / _DT)
        self.space.step(_DT)
        self.body.velocity = (0.0, 0.0)
        if self.space.shape_query(self.shape):
            self.place(before)
            return True
        return False
