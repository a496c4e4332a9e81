"""Fakes for the contact search's tests (execute.contact.spiral_search): a servo whose hand goes where it is told, and
a wrist sensor over a board with a hole."""

import types

import numpy as np


class FakeServo:
    """A servo whose every control step takes `dt` of simulated time and moves the hand to its target."""

    def __init__(self, max_time: float, dt: float = 0.02):
        self.dt, self.max_time, self.t_start = dt, max_time, 0.0
        self.data = types.SimpleNamespace(time=0.0)
        self.targets = []

    def step(self, i, target):
        self.data.time += self.dt
        self.targets.append(target.pos.copy())


class Board:
    """A wrist sensor over a board at height `top_z`: a contact force once the hand's target is below it; within
    `hole_r` of `hole_xy` the surface is `floor_z` instead (a through-slot's floor)."""

    def __init__(self, servo: FakeServo, top_z: float, hole_xy=(9.0, 9.0), hole_r: float = 0.0,
                 floor_z: float = -1.0):
        self.servo, self.top_z, self.floor_z = servo, top_z, floor_z
        self.hole_xy, self.hole_r = np.array(hole_xy), hole_r

    def vector(self, data):
        if not self.servo.targets:
            return np.zeros(3)
        t = self.servo.targets[-1]
        surface = self.floor_z if np.linalg.norm(t[:2] - self.hole_xy) < self.hole_r else self.top_z
        return np.array([0.0, 0.0, 20.0 if t[2] < surface else 0.0])
