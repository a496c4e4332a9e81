"""wipe_table's privileged expert: its strokes cover the stain, and its plan keeps the towel on them."""

import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.pipeline import run_episode
from sim2d3d.skills.wipe import StrokeParams, WipeGeometry, WipeParams, stroke_heights, stroke_plan, wipe_plan
from sim2d3d.tasks.registry import make_task

GEOM = WipeGeometry(np.array([0.42, 0.2]), 0.1, 0.038, 0.0)  # grasp 19 mm up: the ramp ends above the floor
STROKES = np.array([[[0.45, 0.05], [0.55, 0.05]], [[0.55, 0.0], [0.45, 0.0]], [[0.45, -0.05], [0.55, -0.05]]])


def footprint_coverage(cells, path, half_xy, yaw, step=0.002):
    """Share of `cells` (N, 2) the box footprint (half sizes `half_xy`, yaw) covers swept along `path`."""
    c, s = np.cos(yaw), np.sin(yaw)
    R = np.array([[c, -s], [s, c]])
    covered = np.zeros(len(cells), bool)
    for a, b in zip(path[:-1], path[1:]):
        for t in np.linspace(0, 1, max(2, int(np.linalg.norm(b - a) / step))):
            covered |= np.all(np.abs((cells - (a + t * (b - a))) @ R) <= half_xy, axis=1)
    return covered.mean()


@pytest.mark.parametrize("seed", [5005, 5010, 5033])
def test_the_expert_wipes_nearly_all_of_the_stain(seed):
    # before the stroke plan these wiped 35 %, 62 % and 74 %: the towel lost the table while held by position
    r = run_episode(load_config(["scene=wipe_table", "policy=expert", f"seed={seed}"]), pictures=False).result
    assert r.success and r.measure >= 0.98, (seed, r.measure)


def test_the_strokes_the_expert_knows_cover_the_whole_stain():
    task = make_task("wipe_table")
    mod = __import__(type(task).__module__, fromlist=["stroke_path"])
    for seed in range(6):
        s = task.build(seed).state
        path = mod.stroke_path(s.stain, s.towel_size, s.towel_yaw, s.towel_xy)
        # the stain tracker's footprint test without its margin: the path alone covers every cell
        assert footprint_coverage(s.stain.cell_centers(), path, s.towel_size[:2] / 2, s.towel_yaw) == 1.0, seed


def test_the_stroke_plan_wipes_only_along_the_strokes_pressing_ever_lower():
    s = StrokeParams()
    plan, trace = stroke_plan(GEOM, STROKES, s=s, retreat_world=[0.3, 0.0, 0.5])
    z_grasp = GEOM.support_z + GEOM.object_height / 2
    low = [w for w in plan if w.position[2] < z_grasp - 1e-9 and w.gripper == 0.0]
    # in contact: exactly each stroke's start and end, in order, descending from the press to at most the ramp
    assert np.allclose([w.position[:2] for w in low], STROKES.reshape(-1, 2))
    z = np.array([w.position[2] for w in low])
    assert np.all(np.diff(z) <= 1e-12) and np.isclose(z[0], z_grasp - s.press_m)
    assert np.isclose(z[-1], z_grasp - s.press_m - s.press_ramp_m) and z.min() >= GEOM.support_z + s.floor_m
    # between strokes the towel is lifted by step_lift_m; on the way to the first, carried above its grasp
    i = [k for k, w in enumerate(plan) if any(w is v for v in low)]
    for end, start in zip(i[1::2], i[2::2]):
        between = plan[end + 1:start]
        assert between and min(w.position[2] for w in between) >= plan[end].position[2] + s.step_lift_m - 1e-9
    assert max(w.position[2] for w in plan[3:i[0]]) >= z_grasp + s.carry_lift_m - 1e-9
    # the trace (what the ground truth shows) is wipe_plan's for the path of the strokes' ends
    _, same = wipe_plan(GEOM, STROKES.reshape(-1, 2), WipeParams(), retreat_world=[0.3, 0.0, 0.5])
    assert np.array_equal(trace, same)


def test_the_press_ramp_stops_at_the_floor_over_the_support():
    short = WipeGeometry(GEOM.grasp_xy, 0.0, 0.022, 0.1)  # grasp 11 mm up: the floor (10.5 mm) limits it
    plan, _ = stroke_plan(short, STROKES, retreat_world=[0.3, 0.0, 0.5])
    assert min(w.position[2] for w in plan) >= 0.1 + StrokeParams().floor_m - 1e-12
    none, trace = stroke_plan(GEOM, np.zeros((0, 2, 2)), retreat_world=[0.3, 0.0, 0.5])  # no strokes: grasp, let go
    assert np.all(np.isfinite([w.position for w in none])) and none[-1].gripper == 1.0 and len(trace) == 1
    z = stroke_heights(STROKES, 0.02, 0.01)
    assert z.shape == (3, 2) and z[0, 0] == 0.02 and np.isclose(z[-1, 1], 0.01) and np.all(z[1:, 0] == z[:-1, 1])


@pytest.mark.parametrize("bad", [{"press_m": -0.001}, {"press_ramp_m": float("nan")}, {"floor_m": 0.0},
                                 {"step_lift_m": -0.01}, {"set_down_speed": 0.0}])
def test_invalid_stroke_params_raise_naming_the_field(bad):
    with pytest.raises(ValueError, match=next(iter(bad))):
        StrokeParams(**bad)
