"""Smoke tests parameterised over every registered scene (a new scene is covered automatically)."""

import mujoco
import numpy as np
import pytest

from sim2d3d.camera import camera_intrinsics, camera_pose
from sim2d3d.execute import ExecConfig, execute
from sim2d3d.render import SceneRenderer
from sim2d3d.tasks.groundtruth import ground_truth
from sim2d3d.tasks.registry import make_task, scene_names

SCENES = scene_names()


def test_registry_lists_wipe_table_and_names_valid_scenes_in_errors():
    assert "wipe_table" in SCENES
    with pytest.raises(ValueError, match="wipe_table"):
        make_task("no_such_scene")


@pytest.mark.parametrize("scene", SCENES)
def test_steps_10s_under_random_control_without_warnings(scene):
    task = make_task(scene)
    ep = task.build(0)
    m, d = ep.model, ep.data
    rng = np.random.default_rng(0)
    lo, hi = m.actuator_ctrlrange[:, 0], m.actuator_ctrlrange[:, 1]
    steps_per_change = int(0.1 / m.opt.timestep)
    for _ in range(int(10.0 / 0.1)):
        d.ctrl[:] = rng.uniform(lo, hi)
        mujoco.mj_step(m, d, nstep=steps_per_change)
    assert np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))
    warnings = {mujoco.mjtWarning(i).name: int(d.warning[i].number) for i in range(len(d.warning)) if d.warning[i].number}
    assert warnings == {}


@pytest.mark.parametrize("scene", SCENES)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_ground_truth_is_visible_and_in_the_seed_format(scene, seed):
    task = make_task(scene)
    ep = task.build(seed)
    r = SceneRenderer(ep.model, width=640, height=480)
    frames = r.render_all(ep.data, ep.camera)
    r.close()
    K = camera_intrinsics(ep.model, ep.camera, 640, 480)
    T = camera_pose(ep.model, ep.data, ep.camera)
    gt = ground_truth(frames.seg, ep.affordance_geom_ids, task.expert(ep).trace_world, K, T, (640, 480))
    assert gt is not None
    x0, y0, x1, y1 = gt.box
    assert 0 <= x0 < x1 <= 1000 and 0 <= y0 < y1 <= 1000
    assert (x1 - x0) * (y1 - y0) > 100  # > 0.01 % of the image, in [0,1000)^2 units
    assert 3 <= len(gt.trace) <= 10
    assert np.all((gt.trace >= 0) & (gt.trace < 1000))


@pytest.mark.parametrize("scene", SCENES)
def test_instruction_names_the_attributes_in_the_scene(scene):
    for seed in range(5):
        ep = make_task(scene).build(seed)
        for value in ep.attributes.values():
            assert str(value) in ep.instruction
        if "color" in ep.attributes:  # the affordance object shows that colour
            from sim2d3d.tasks.palette import COLORS

            rgba = ep.model.geom_rgba[ep.affordance_geom_ids[0]]
            assert np.allclose(rgba[:3], COLORS[ep.attributes["color"]])


@pytest.mark.parametrize("scene", SCENES)
def test_expert_succeeds_on_ten_seeds(scene):
    task = make_task(scene)
    wins = []
    for seed in range(10):
        ep = task.build(seed)
        res = execute(ep.model, ep.data, task.expert(ep).plan, ep.robot, ExecConfig(max_time=task.horizon_s),
                      on_control_step=lambda m, d, t: task.on_control_step(ep))
        out = task.evaluate(ep)
        wins.append(res.status == "ok" and out.success)
    assert sum(wins) == 10, wins


@pytest.mark.parametrize("scene", SCENES)
def test_doing_nothing_fails(scene):
    task = make_task(scene)
    for seed in range(3):
        ep = task.build(seed)
        mujoco.mj_step(ep.model, ep.data, nstep=500)
        assert not task.evaluate(ep).success
