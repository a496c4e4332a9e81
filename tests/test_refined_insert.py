"""`execution.assist=refined`'s insertion: the spiral search bounded by the horizon, the guarded descent's
hover and the validated search parameters (what the refined plan reads is checked in test_refined.py)."""

import types

import numpy as np
import pytest

from sim2d3d.skills import get_skill


class _FakeServo:
    """A servo whose every control step takes `dt` of simulated time and moves the hand to its target."""

    def __init__(self, max_time: float, dt: float = 0.02):
        self.dt, self.max_time, self.t_start = dt, max_time, 0.0
        self.data = types.SimpleNamespace(time=0.0)
        self.targets = []

    def step(self, i, target):
        self.data.time += self.dt
        self.targets.append(target.pos.copy())


class _Board:
    """A wrist sensor over a board without a hole at height `top_z`: a contact force once the hand's target is below it."""

    def __init__(self, servo: _FakeServo, top_z: float):
        self.servo, self.top_z = servo, top_z

    def vector(self, data):
        below = bool(self.servo.targets) and self.servo.targets[-1][2] < self.top_z
        return np.array([0.0, 0.0, 20.0 if below else 0.0])


def test_the_spiral_search_stops_while_the_reserve_of_the_horizon_is_left():
    """Every probe touches the board: a 4 cm search would run all its probes (far past a 12 s budget); it stops
    before a probe would start with under SEARCH_RESERVE_S left, and says it found no way down."""
    from sim2d3d.execute.contact import SEARCH_RESERVE_S, spiral_offsets, spiral_search
    from sim2d3d.execute.interpolate import Pose

    q = np.array([0.0, 1.0, 0.0, 0.0])
    here, goal = Pose(np.array([0.5, 0.0, 0.1]), q), Pose(np.array([0.5, 0.0, 0.05]), q)
    servo = _FakeServo(max_time=12.0)
    end, off = spiral_search(servo, 0, here, goal, 0.025, 1.0, _Board(servo, 0.09), 2.5, 0.04)
    assert off is None
    used = servo.data.time
    assert used <= 12.0 - SEARCH_RESERVE_S + 2.0  # the last probe started inside the budget less the reserve ...
    assert used > 12.0 - SEARCH_RESERVE_S - 2.0  # ... and the search used the time it had
    spiral = spiral_offsets(0.04)
    at = np.array([np.min(np.linalg.norm(spiral - (t[:2] - goal.pos[:2]), axis=1)) < 1e-9 for t in servo.targets])
    probed = {int(np.argmin(np.linalg.norm(spiral - (t[:2] - goal.pos[:2]), axis=1))) for t in np.array(servo.targets)[at]}
    assert 5 < len(probed) < len(spiral) and probed == set(range(len(probed)))  # in order, cut short of the spiral


def test_the_refined_insert_is_guarded_from_higher_with_the_search_radius_and_literal_is_not():
    from skill_lifts import ROBOT, synthetic_lift

    from sim2d3d.skills.pick_place import PickPlaceParams

    lift = synthetic_lift((0.45, 0.2), 0.07, (0.02, 0.02), [[0.45, 0.2, 0.03], [0.55, 0.0, 0.06]])
    skill = get_skill("pick_place")
    params = {"mode": "insert", "insert_hover_m": 0.045}
    literal, refined = skill.plan(lift, params, ROBOT), skill.plan(lift, params, ROBOT, assist="refined")
    p = PickPlaceParams()
    guarded = [w for w in refined.plan if w.stop_force_n > 0]
    assert len(guarded) == 1 and guarded[0].search_radius_m == p.insert_search_radius_m
    assert not any(w.stop_force_n > 0 or w.search_radius_m > 0 for w in literal.plan)
    k = [i for i, w in enumerate(refined.plan) if w.stop_force_n > 0][0]
    release = refined.plan[k].position
    assert refined.plan[k - 1].position[2] - release[2] == pytest.approx(0.045 + p.insert_guard_clear_m)
    assert literal.plan[k - 1].position[2] - literal.plan[k].position[2] == pytest.approx(0.045)
    for bad in ({"insert_search_radius_m": -0.01}, {"insert_guard_clear_m": -0.01}, {"insert_stop_force_n": 0.0}):
        with pytest.raises(ValueError, match=next(iter(bad))):
            PickPlaceParams.resolve(bad)
