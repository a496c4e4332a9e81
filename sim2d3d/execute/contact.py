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

from typing import NamedTuple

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


SEARCH_STEP_M = 0.007  # probe spacing near the centre, along the spiral and between its turns [m]: a peg hanging a
# few degrees tilted in the grip goes in only within ~2.5 mm of one offset, and at 0 px that offset is near the centre
# (10 mm there missed it on a development seed)
SEARCH_LIFT_M = 0.006  # lift off the contact before moving to the next probe [m] (>= the 3 mm a descent at 25 mm/s
# makes before its tare, TARE_STEP: 4 mm let the next contact come before the tare, unseen: 6/40 on dev seeds)
SEARCH_SHORT_M = 0.004  # a descent that stops closer than this to its goal went through [m]
SEARCH_MOVE_SPEEDUP = 3.0  # lift and shift between probes this many times the descent speed (no contact expected)
SEARCH_RESERVE_S = 5.0  # no probe starts with less of the plan's time budget left [s]: release, lift and retreat


class SearchPattern(NamedTuple):
    """Where the spiral search probes and what counts as going through (lengths [m]); build with
    `search_pattern`, which validates. The defaults and why: `SEARCH_PATTERN_NOTE`."""

    step_m: float = SEARCH_STEP_M  # probe spacing out to `dense_m`
    far_step_m: float = 0.013  # probe spacing beyond it
    dense_m: float = 0.01  # radius of the dense centre
    drop_m: float = 0.02  # a stop this far below the first probe's contact went into an opening


SEARCH_PATTERN_NOTE = """Why the search spiral is dense only at its centre: a probe catches an opening whose centre is
within about the peg's clearance (7-9 mm in insert_round_peg) of it, so probes 13 mm apart beyond the first
centimetre (about sqrt(3) x 7.5 mm, where neighbouring capture discs still meet) cover twice the area per probe of
7 mm ones, and the ~40 probes a 30 s horizon holds reach ~4.5 cm instead of ~2.5 cm, against a release error of
mean 4.2 cm at 10 px (skills.pick_place.INSERT_SEARCH_NOTE); the first turn stays 7 mm apart for a peg tilted in
the grip (narrow window, near the centre at 0 px). Development seeds (insert_round_peg 7000:7040 and 3000:3010,
oracle, 10 px): uniform 7 mm 12/40 and 4/10; far step 11 mm 16/40, 13 mm 19/40, 15 mm 16/40 (4/10 each).
A peg going into the (through-)slot stops on the table below it, 0.5-1.5 cm above the seated goal when it hangs lower
in the grip, i.e. more than SEARCH_SHORT_M: it is seen by its height instead, 3.5-4 cm below the board's contact
(`drop_m` 2 cm: more than half the 3.5 cm board, and more than the board's contact height varies between probes:
the first ~5 mm higher, later ones drift a few mm; on one dev seed (7008) probes stopped 1.5-1.7 cm lower).
A peg off the board's edge drops as far (a height cannot tell the two apart); it is released there."""


def search_pattern(**fields: float) -> SearchPattern:
    """A validated `SearchPattern`: every length > 0 and `far_step_m` >= `step_m` (else ValueError naming it)."""
    bad = set(fields) - set(SearchPattern._fields)
    if bad:
        raise ValueError(f"unknown search pattern field(s) {sorted(bad)}; valid: {SearchPattern._fields}")
    p = SearchPattern(**fields)
    for name in SearchPattern._fields:
        if not (np.isfinite(getattr(p, name)) and getattr(p, name) > 0):
            raise ValueError(f"SearchPattern.{name} must be > 0, got {getattr(p, name)}")
    if p.far_step_m < p.step_m:
        raise ValueError(f"SearchPattern.far_step_m ({p.far_step_m}) must be >= step_m ({p.step_m})")
    return p


SEARCH_PATTERN = search_pattern()


def wiggle_offsets(radius_m: float, step_m: float, across_xy) -> np.ndarray:
    """xy offsets (K, 2) [m] of a fine search (a tight hole, skills.insert): the points of a square grid `step_m`
    apart within `radius_m`, first the row along `across_xy` (the hand's axis across its fingers, where a held peg
    sits off-centre), nearest first, alternating sides, then the rows beside it, nearer ones first."""
    u = np.asarray(across_xy, float) / np.linalg.norm(across_xy)
    v = np.array([-u[1], u[0]])
    n = int(np.floor(radius_m / step_m + 1e-9))
    ks = sorted(range(-n, n + 1), key=lambda k: (abs(k), -k))  # 0, 1, -1, 2, -2, ...
    grid = [(a, b) for b in ks for a in ks if np.hypot(a, b) * step_m <= radius_m + 1e-12]
    return np.array([step_m * (a * u + b * v) for a, b in grid])


def spiral_offsets(radius_m: float, step_m: float = SEARCH_STEP_M, far_step_m: float | None = None,
                   dense_m: float = 0.0) -> np.ndarray:
    """xy offsets (K, 2) [m] of a bounded search: the centre, then a spiral whose radius grows by the
    local step per turn, with points that step apart along it, out to `radius_m`; the step is `step_m`
    inside radius `dense_m` and `far_step_m` (default `step_m`: an Archimedean spiral) beyond."""
    far = step_m if far_step_m is None else far_step_m
    out, theta, r = [np.zeros(2)], 2 * np.pi, step_m
    while r <= radius_m + 1e-12:
        out.append(r * np.array([np.cos(theta), np.sin(theta)]))
        step = step_m if r < dense_m - 1e-12 else far
        theta += step / r
        r += step * (step / r) / (2 * np.pi)
    return np.array(out)


def search_offsets(radius_m: float, pattern: SearchPattern = SEARCH_PATTERN) -> np.ndarray:
    """The probes' xy offsets (K, 2) [m] of `pattern` out to `radius_m`."""
    return spiral_offsets(radius_m, pattern.step_m, pattern.far_step_m, pattern.dense_m)


def went_down(stop_z: float, goal_z: float, contact_z: float | None, pattern: SearchPattern = SEARCH_PATTERN) -> bool:
    """Whether a probe's descent went through (heights of the hand [m]): it stopped within `SEARCH_SHORT_M`
    of its goal, or `pattern.drop_m` below `contact_z`, where the first probe touched (None: no contact yet)."""
    return stop_z - goal_z < SEARCH_SHORT_M or (contact_z is not None and contact_z - stop_z > pattern.drop_m)


def time_left(servo) -> float:
    """Seconds of the plan's time budget left (the servo's `max_time`, the scene's horizon) [s]."""
    return float(servo.max_time - (servo.data.time - servo.t_start))


def spiral_search(servo, i: int, here: Pose, goal: Pose, speed: float, max_ang_speed: float, force: HandForce,
                  stop_force_n: float, radius_m: float, pattern: SearchPattern = SEARCH_PATTERN,
                  offsets: np.ndarray | None = None) -> tuple[Pose, np.ndarray | None]:
    """A guarded descent to `goal`; where contact stops it short (a peg on the board), lift, move to
    the next point of the search spiral (`search_offsets(radius_m, pattern)`) and descend again, while at least
    `SEARCH_RESERVE_S` of the time budget is left. A descent went through when it reaches the goal,
    stops within `SEARCH_SHORT_M` of it, or stops `pattern.drop_m` below the first probe's contact
    (`went_down`). `offsets` (K, 2) [m]: probe these instead (`wiggle_offsets`). Returns the pose where it ended
    and the xy offset [m] at which a descent went through (None: the search found no way down)."""
    z_contact = None
    for k, off in enumerate(search_offsets(radius_m, pattern) if offsets is None else offsets):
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
        stop_z = probe.pos[2] if touched is None else touched.pos[2]
        if went_down(stop_z, probe.pos[2], z_contact):
            return (probe if touched is None else touched), off
        z_contact = stop_z if z_contact is None else z_contact
        here = touched
    return here, None
