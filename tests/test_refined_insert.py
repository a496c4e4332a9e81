"""`execution.assist=refined`'s insertion: the spiral search bounded by the horizon, the guarded descent's
hover and the validated search parameters (what the refined plan reads is checked in test_refined.py)."""

import numpy as np
import pytest
from contact_fakes import Board, FakeServo

from sim2d3d.skills import get_skill


def test_the_spiral_search_stops_while_the_reserve_of_the_horizon_is_left():
    """Every probe touches the board: a 4 cm search would run all its probes (far past a 12 s budget); it stops
    before a probe would start with under SEARCH_RESERVE_S left, and says it found no way down."""
    from sim2d3d.execute.contact import SEARCH_RESERVE_S, search_offsets, spiral_search
    from sim2d3d.execute.interpolate import Pose

    q = np.array([0.0, 1.0, 0.0, 0.0])
    here, goal = Pose(np.array([0.5, 0.0, 0.1]), q), Pose(np.array([0.5, 0.0, 0.05]), q)
    servo = FakeServo(max_time=12.0)
    end, off = spiral_search(servo, 0, here, goal, 0.025, 1.0, Board(servo, 0.09), 2.5, 0.04)
    assert off is None
    used = servo.data.time
    assert used <= 12.0 - SEARCH_RESERVE_S + 2.0  # the last probe started inside the budget less the reserve ...
    assert used > 12.0 - SEARCH_RESERVE_S - 2.0  # ... and the search used the time it had
    spiral = search_offsets(0.04)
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


def test_the_uniform_spiral_is_archimedean_and_the_far_part_is_sparser():
    """Uniform (no far step): r = step * theta / 2 pi at every point (the old spiral); with a far step the points
    are `step_m` apart inside `dense_m` and `far_step_m` beyond, radii grow, and every point of the disc is within
    0.75 far step of a probe (checked on a grid)."""
    from sim2d3d.execute.contact import spiral_offsets

    u = spiral_offsets(0.03, 0.007)
    theta = np.unwrap(np.arctan2(u[1:, 1], u[1:, 0])) + 2 * np.pi
    assert np.allclose(np.linalg.norm(u[1:], axis=1), 0.007 * theta / (2 * np.pi), atol=1e-9)
    s = spiral_offsets(0.045, 0.007, 0.013, 0.01)
    r = np.linalg.norm(s, axis=1)
    assert np.all(np.diff(r) > 0) and r[-1] <= 0.045 and len(s) < len(spiral_offsets(0.045, 0.007))
    gaps = np.linalg.norm(np.diff(s[1:], axis=0), axis=1)
    inner = r[1:-1] < 0.01 - 1e-9
    assert np.allclose(gaps[inner], 0.007, rtol=0.1) and np.allclose(gaps[~inner], 0.013, rtol=0.1)
    g = np.stack(np.meshgrid(np.linspace(-0.035, 0.035, 41), np.linspace(-0.035, 0.035, 41)), -1).reshape(-1, 2)
    g = g[np.linalg.norm(g, axis=1) < 0.045 - 0.013]
    nearest = np.min(np.linalg.norm(g[:, None] - s[None], axis=2), axis=1)
    assert nearest.max() < 0.75 * 0.013


def test_a_descent_went_down_by_reaching_its_goal_or_dropping_well_below_the_first_contact():
    from sim2d3d.execute.contact import SEARCH_SHORT_M, search_pattern, went_down

    p = search_pattern(drop_m=0.02)
    assert went_down(0.050 + SEARCH_SHORT_M / 2, 0.050, None, p)  # at the goal
    assert not went_down(0.090, 0.050, None, p)  # the first contact, on the board
    assert not went_down(0.080, 0.050, 0.095, p)  # 15 mm lower: a board probe, not an opening
    assert went_down(0.062, 0.050, 0.095, p)  # 33 mm lower: the floor under the slot, 12 mm above the goal


def test_the_search_stops_at_the_first_probe_over_the_slot_seen_by_its_drop():
    """A board at 9 cm with a slot (floor 3.5 cm lower, still 2.5 cm above the goal) 2.6 cm off the goal: the search
    returns the offset of the first probe (in order) inside the slot, found by the height it stopped at."""
    from sim2d3d.execute.contact import search_offsets, spiral_search
    from sim2d3d.execute.interpolate import Pose

    q = np.array([0.0, 1.0, 0.0, 0.0])
    here, goal = Pose(np.array([0.5, 0.0, 0.1]), q), Pose(np.array([0.5, 0.0, 0.03]), q)
    hole = np.array([0.5 - 0.018, 0.019])
    servo = FakeServo(max_time=60.0)
    end, off = spiral_search(servo, 0, here, goal, 0.025, 1.0, Board(servo, 0.09, hole, 0.008, 0.055), 2.5, 0.045)
    probes = search_offsets(0.045)
    first = next(o for o in probes if np.linalg.norm(goal.pos[:2] + o - hole) < 0.008)
    assert off is not None and np.allclose(off, first)
    assert 0.055 - 0.003 < end.pos[2] < 0.055 + 0.002


def test_the_search_pattern_is_validated():
    from sim2d3d.execute.contact import SEARCH_PATTERN, search_pattern

    assert SEARCH_PATTERN.far_step_m >= SEARCH_PATTERN.step_m > 0
    for bad, match in (({"step_m": 0.0}, "step_m"), ({"drop_m": -0.01}, "drop_m"),
                       ({"far_step_m": 0.005}, "far_step_m"), ({"dense_m": float("nan")}, "dense_m"),
                       ({"wide_m": 0.01}, "wide_m")):
        with pytest.raises(ValueError, match=match):
            search_pattern(**bad)
