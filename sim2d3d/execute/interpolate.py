"""TCP segment interpolation: a straight move between two poses, sampled at control steps.

Position moves linearly at <= the waypoint speed, orientation by slerp at <= `max_ang_speed`; both
finish together, on the last of `n_steps` control steps (the IK is given the pose at the END of
each step, so step k of n is at fraction s = k / n).
"""

from __future__ import annotations

import math
from typing import Iterator, NamedTuple

import numpy as np

from sim2d3d.execute.plan import quat_angle, slerp

MIN_ANGLE = 1e-9  # [rad] below this the orientation is taken as the goal's (no slerp)


class Pose(NamedTuple):
    """A TCP pose: world position (3,) [m] and unit quaternion (4,) w x y z."""

    pos: np.ndarray
    quat: np.ndarray


class Segment(NamedTuple):
    """A move from `start` to `goal` in `n_steps` control steps of `dt` [s]."""

    start: Pose
    goal: Pose
    distance: float  # [m]
    angle: float  # [rad]
    duration: float  # [s] the slower of distance / speed and angle / max_ang_speed
    n_steps: int  # ceil(duration / dt), at least 1

    def pose(self, k: int) -> Pose:
        """Target at the end of control step k (1 <= k <= n_steps)."""
        s = k / self.n_steps
        p0, q0 = self.start
        p1, q1 = self.goal
        quat = slerp(q0, q1, s) if self.angle > MIN_ANGLE else q1
        return Pose(p0 + s * (p1 - p0), quat)

    def poses(self) -> Iterator[Pose]:
        """The targets of control steps 1 .. n_steps."""
        return (self.pose(k) for k in range(1, self.n_steps + 1))


def plan_segment(start: Pose, goal: Pose, speed: float, max_ang_speed: float, dt: float) -> Segment:
    """Segment start -> goal at <= `speed` [m/s] and <= `max_ang_speed` [rad/s], steps of `dt` [s]."""
    if not (speed > 0 and max_ang_speed > 0 and dt > 0):
        raise ValueError(f"speed, max_ang_speed and dt must be > 0, got {speed}, {max_ang_speed}, {dt}")
    distance = float(np.linalg.norm(goal.pos - start.pos))
    angle = quat_angle(start.quat, goal.quat)
    duration = max(distance / float(speed), angle / max_ang_speed)
    n_steps = max(1, int(math.ceil(duration / dt - 1e-9)))
    return Segment(start, goal, distance, angle, duration, n_steps)
