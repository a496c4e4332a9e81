"""Named cameras (`camera=NAME`): declared once as data, rendered as the camera model says, scenes in view."""

import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

from sim2d3d.camera import CAMERA_VIEWS, CAMERAS, camera_intrinsics, camera_pose, project, unproject
from sim2d3d.config import ConfigError, load_config
from sim2d3d.paths import assets_dir
from sim2d3d.pipeline import run_episode
from sim2d3d.render import SceneRenderer
from sim2d3d.camera.views import DEFAULT_CAMERA
from sim2d3d.tasks.registry import make_task, scene_names
from scene_sample import SCENES
from sim2d3d.tasks.visible import objects_in_view

W, H = 640, 480


def test_front_is_the_tabletop_camera_as_authored():
    cam = next(c for c in ET.parse(assets_dir() / "tabletop" / "tabletop.xml").getroot().iter("camera")
               if c.get("name") == "front")
    view = CAMERA_VIEWS["front"]
    assert np.allclose([float(x) for x in cam.get("pos").split()], view.pos)
    assert float(cam.get("fovy")) == view.fovy
    xy = np.array([float(x) for x in cam.get("xyaxes").split()]).reshape(2, 3)
    assert np.allclose(xy, view.xyaxes().reshape(2, 3), atol=2e-4)  # same axes, to the xml's 4 decimals
    assert {"front", "near", "side"} <= set(CAMERAS) and 0.8 <= CAMERA_VIEWS["near"].distance() <= 1.0


@pytest.mark.parametrize("camera", CAMERAS)
def test_the_camera_model_matches_what_mujoco_renders(camera):
    """Table pixels lifted with the camera model lie on the table plane (z = 0), and project back."""
    ep = make_task("put_in_bowl").build(1, camera=camera)
    table = ep.model.geom("table_top").id
    with SceneRenderer(ep.model, W, H) as r:
        depth, seg = r.depth(ep.data, ep.camera), r.segmentation(ep.data, ep.camera)
    K, T = camera_intrinsics(ep.model, ep.camera, W, H), camera_pose(ep.model, ep.data, ep.camera)
    rows, cols = np.nonzero(seg == table)
    pick = np.linspace(0, len(rows) - 1, 200).astype(int)
    uv = np.stack([cols[pick] + 0.5, rows[pick] + 0.5], 1)
    points = unproject(uv, depth[rows[pick], cols[pick]], K, T)
    assert np.all((points[:, 2] > -0.041) & (points[:, 2] < 1e-4))  # on the table's box (top 0, 4 cm thick)
    assert np.quantile(np.abs(points[:, 2]), 0.9) < 1e-4  # [m], most on its top face (a few on its edge)
    back, z = project(points, K, T)
    assert np.abs(back - uv).max() < 1e-6 and np.all(z > 0)
    # and the other way: a known point on the table projects onto a table pixel at its depth
    (px,), (d,) = project([[0.45, 0.12, 0.0]], K, T)
    i, j = int(px[1]), int(px[0])
    if seg[i, j] == table:
        assert depth[i, j] == pytest.approx(d, abs=3e-3)


def _cut(seg, objects) -> list[str]:
    """The named objects (all but the table and distractors) missing from `seg` or touching its border."""
    shown = {v.name: v for v in objects_in_view(seg, objects, (W, H))}
    return [o.name for o in objects if o.role != "distractor" and o.category != "table"
            and (o.name not in shown or not (0 < shown[o.name].box_px[0] and 0 < shown[o.name].box_px[1]
                                            and shown[o.name].box_px[2] < W and shown[o.name].box_px[3] < H))]


def _opened(ep) -> mujoco.MjData:
    """The episode's state with every scene joint (not the robot's) at its far limit: drawers out, doors open."""
    m, d = ep.model, mujoco.MjData(ep.model)
    d.qpos[:] = ep.data.qpos
    for j in range(m.njnt):
        if m.jnt_type[j] in (mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_HINGE) and m.jnt_limited[j] \
                and not m.joint(j).name.startswith(ep.robot.prefix):
            lo, hi = m.jnt_range[j]
            d.qpos[m.jnt_qposadr[j]] = hi if abs(hi) >= abs(lo) else lo
    mujoco.mj_forward(m, d)
    return d


@pytest.mark.parametrize("camera", CAMERAS)
def test_every_scene_shows_its_task_objects_whole(camera):
    """The task objects, the places named and the furniture are whole in view, also with every drawer
    pulled out and door swung open to its limit, and so is where the expert moves things."""
    for scene in SCENES:
        task = make_task(scene)
        for seed in (0, 5):
            ep = task.build(seed, camera=camera)
            assert ep.camera == camera
            with SceneRenderer(ep.model, W, H) as r:
                seg = r.segmentation(ep.data, ep.camera)
                seg_open = r.segmentation(_opened(ep), ep.camera)
            mask = np.isin(seg, task.affordance_for(ep))
            edge = mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any()
            assert mask.sum() > 50 and not edge, (scene, seed, int(mask.sum()))
            objects = task.scene_objects(ep)
            assert _cut(seg, objects) == [] and _cut(seg_open, objects) == [], (scene, seed)
            K, T = camera_intrinsics(ep.model, ep.camera, W, H), camera_pose(ep.model, ep.data, ep.camera)
            px, z = project(task.expert(ep).trace_world, K, T)  # where the task moves things: in view too
            assert np.all(z > 0) and np.all((px >= 0) & (px < [W, H])), (scene, seed)


def test_near_shows_task_objects_larger_than_the_other_views():
    """The default view is the one where the task objects are largest (each scene, seed 1)."""
    assert DEFAULT_CAMERA == "near" and all(make_task(s).camera == DEFAULT_CAMERA for s in scene_names())
    for scene in SCENES:
        task, pixels = make_task(scene), {}
        for camera in CAMERAS:
            ep = task.build(1, camera=camera)
            with SceneRenderer(ep.model, W, H) as r:
                seg = r.segmentation(ep.data, ep.camera)
            pixels[camera] = int(np.isin(seg, task.affordance_for(ep)).sum())
        assert pixels["near"] > max(pixels["front"], pixels["side"]), (scene, pixels)


def test_near_shows_where_the_table_ends():
    """A photograph of a table shows its edge: from the default view the top's near edge is above the
    bottom of the picture across its middle half, and the studio table's apron and legs show below it."""
    ep = make_task("put_in_bowl").build(1, camera=DEFAULT_CAMERA, style="studio")
    m = ep.model
    with SceneRenderer(m, W, H) as r:
        seg = r.segmentation(ep.data, ep.camera)
    on_top = seg[:, W // 4: 3 * W // 4] == m.geom("table_top").id
    lowest = H - 1 - np.argmax(on_top[::-1], axis=0)  # the top's lowest pixel row in each column
    assert on_top.any(axis=0).all() and lowest.max() < H - 20, int(lowest.max())
    leg_wood = m.material("studio_leg_wood").id
    legs = [g for g in range(m.ngeom) if m.geom_bodyid[g] == m.body("studio").id and m.geom_matid[g] == leg_wood]
    assert np.isin(seg, legs).sum() > 0.01 * W * H


@pytest.mark.parametrize("camera", ["near", "side"])
def test_an_oracle_episode_succeeds_from_each_camera(camera):
    for scene in ("put_in_bowl", "open_drawer"):
        r = run_episode(load_config([f"scene={scene}", "seed=2", f"camera={camera}"])).result
        assert r.success, (scene, camera, r.failure)


def test_the_default_camera_is_the_scene_own():
    a = run_episode(load_config(["seed=3"])).result.to_dict()
    b = run_episode(load_config(["seed=3", f"camera={DEFAULT_CAMERA}"])).result.to_dict()
    for r in (a, b):
        r.pop("timings_s")
    assert a == b


def test_a_bad_view_declaration_is_refused():
    from sim2d3d.camera.views import CameraView, checked

    ok = CAMERA_VIEWS["near"]
    for bad in (ok._replace(fovy=0.0), ok._replace(fovy=190.0), ok._replace(lookat=ok.pos),
                ok._replace(lookat=(ok.pos[0], ok.pos[1], 0.0)), ok._replace(pos=(np.nan, 0, 1)), ok._replace(name="a b")):
        with pytest.raises(ValueError):
            checked(bad)
    assert checked(CameraView("top2", (0.4, 0.0, 1.5), (0.41, 0.0, 0.0), 60.0, "")) is not None


def test_unknown_cameras_are_one_error_naming_the_valid_ones():
    with pytest.raises(ConfigError) as e:
        load_config(["camera=top"])
    assert "camera" in str(e.value) and all(c in str(e.value) for c in CAMERAS) and "\n" not in str(e.value)
    with pytest.raises(ValueError, match="not one of front, near, side"):
        make_task("put_in_bowl").build(0, camera="top")


def test_camera_jitter_moves_the_chosen_camera():
    from sim2d3d.config import task_config

    cfg = task_config(load_config(["scene=put_in_bowl", "scene.camera_jitter=true"]))
    for camera in ("near", "side"):
        still = make_task("put_in_bowl").build(4, camera=camera)
        moved = make_task("put_in_bowl", cfg).build(4, camera=camera)
        a, b = (camera_pose(e.model, e.data, camera) for e in (still, moved))
        assert np.allclose(a[:3, :3], b[:3, :3]) and 0 < np.abs(a[:3, 3] - b[:3, 3]).max() <= 0.02
        assert np.allclose(a[:3, 3], CAMERA_VIEWS[camera].pos)
