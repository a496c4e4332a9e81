"""Contact sensing at the hand: what a wrist force/torque sensor reads, for contact-terminated moves.

`HandForce` is the force the arm transmits to the hand. The squeeze on a held object is internal
to the hand and does not show; its weight does (tared away at the start of a guarded move), and so
does whatever the fingers or the object bump into. A waypoint with ``stop_force_n > 0`` ends its
move at the first control step where this force, tared at the start of the move, changed by more
(`guarded_move`); with ``search_radius_m > 0`` too, a stop short of the goal starts `spiral_search`,
bounded by its radius and by the plan's time budget (the scene's horizon): no probe starts with less
than `SEARCH_RESERVE_S` left, so the plan still releases and retreats in time.
"""

from __future__ import annotations

import mujoco
import numpy as np

from sim2d3d.execute.interpolate import Pose, plan_segment

DEBOUNCE_STEPS = 2  # control steps in a row over the threshold that count as contact
TARE_STEP = 6  # the control step of a guarded move whose reading is its zero (the start jolts for ~4)


class HandForce:
    """A wrist F/T sensor: the force [N] the arm transmits to the hand (`hand_body`'s interaction
    force with its parent, world axes), from MuJoCo's post-constraint RNE."""

    def __init__(self, model: mujoco.MjModel, hand_body: str):
        self.model, self.body = model, model.body(hand_body).id

    def __call__(self, data: mujoco.MjData) -> float:
        return float(np.linalg.norm(self.vector(data)))

    def vector(self, data: mujoco.MjData) -> np.ndarray:
        """The force on the hand from the arm (3,) [N] (gravity and inertia of what it holds included)."""
        mujoco.mj_rnePostConstraint(self.model, data)
        return data.cfrc_int[self.body, 3:].copy()


def guarded_move(servo, i: int, here: Pose, goal: Pose, speed: float, max_ang_speed: float,
                 force: HandForce, stop_force_n: float) -> Pose | None:
    """Moves along the segment here -> goal; returns the commanded pose where the hand force, tared
    on the move's `TARE_STEP`-th control step (as an F/T sensor is before a guarded move: a held
    object's weight is no contact, nor is the jolt of starting to move), changed by more than
    `stop_force_n` for `DEBOUNCE_STEPS` steps in a row (the move ends there), or None when the goal
    was reached."""
    tare, above = None, 0
    for k, target in enumerate(plan_segment(here, goal, speed, max_ang_speed, servo.dt).poses()):
        servo.step(i, target)
        if k < TARE_STEP:
            continue
        f = force.vector(servo.data)
        tare = f if tare is None else tare
        above = above + 1 if np.linalg.norm(f - tare) > stop_force_n else 0
        if above >= DEBOUNCE_STEPS:
            return target
    return None


SEARCH_STEP_M = 0.007  # probe spacing along the spiral and between its turns [m]: no point of the searched disc
# is farther than ~0.7 step (5 mm) from a probe; a peg's clearance in its slot is 7-9 mm in insert_round_peg, but
# one hanging a few degrees tilted in the grip goes in only within ~2.5 mm of one offset (10 mm missed it at 0 px)
SEARCH_LIFT_M = 0.006  # lift off the contact before moving to the next probe [m]
SEARCH_SHORT_M = 0.004  # a descent that stops closer than this to its goal went through [m]
SEARCH_MOVE_SPEEDUP = 3.0  # lift and shift between probes this many times the descent speed (no contact expected)
SEARCH_RESERVE_S = 5.0  # no probe starts with less of the plan's time budget left [s]: release, lift and retreat


def spiral_offsets(radius_m: float, step_m: float = SEARCH_STEP_M) -> np.ndarray:
    """xy offsets (K, 2) [m] of a bounded search: the centre, then an Archimedean spiral (r = step *
    turns) with points `step_m` apart along it, out to `radius_m`."""
    out, theta = [np.zeros(2)], 2 * np.pi
    while True:
        r = step_m * theta / (2 * np.pi)
        if r > radius_m + 1e-12:
            return np.array(out)
        out.append(r * np.array([np.cos(theta), np.sin(theta)]))
        theta += step_m / r


def time_left(servo) -> float:
    """Seconds of the plan's time budget left (the servo's `max_time`, the scene's horizon) [s]."""
    return float(servo.max_time - (servo.data.time - servo.t_start))


def spiral_search(servo, i: int, here: Pose, goal: Pose, speed: float, max_ang_speed: float, force: HandForce,
                  stop_force_n: float, radius_m: float) -> tuple[Pose, np.ndarray | None]:
    """A guarded descent to `goal`; where contact stops it short (a peg on the board), lift, move to
    the next point of `spiral_offsets(radius_m)` and descend again, while at least `SEARCH_RESERVE_S`
    of the time budget is left. Returns the pose where it ended and the xy offset [m] at which a
    descent went through (None: the search found no way down)."""
    for k, off in enumerate(spiral_offsets(radius_m)):
        if k and time_left(servo) < SEARCH_RESERVE_S:
            return here, None
        probe = Pose(goal.pos + np.array([off[0], off[1], 0.0]), goal.quat)
        if k:
            up = Pose(here.pos + np.array([0.0, 0.0, SEARCH_LIFT_M]), goal.quat)
            over = Pose(np.array([probe.pos[0], probe.pos[1], up.pos[2]]), goal.quat)
            fast = speed * SEARCH_MOVE_SPEEDUP
            for target in (*plan_segment(here, up, fast, max_ang_speed, servo.dt).poses(),
                           *plan_segment(up, over, fast, max_ang_speed, servo.dt).poses()):
                servo.step(i, target)
            here = over
        touched = guarded_move(servo, i, here, probe, speed, max_ang_speed, force, stop_force_n)
        if touched is None or touched.pos[2] - probe.pos[2] < SEARCH_SHORT_M:
            return (probe if touched is None else touched), off
        here = touched
    return here, None
