"""perturb.camera: level 0 is the unperturbed episode; a level moves the camera about its look-at point by
the recorded offsets and nothing else; the ground truth follows (checked with OpenCV); task objects stay
in view (draws that cut one are redrawn); expert and oracle still succeed at level 3; reproducible."""

from __future__ import annotations

import itertools

import cv2
import mujoco
import numpy as np
import pytest

from sim2d3d.camera.mujoco_camera import T_world_cam_look_at, look_at_quat
from sim2d3d.camera.pinhole import intrinsics
from sim2d3d.camera.views import camera_view
from sim2d3d.config import load_config
from sim2d3d.parsing.coords import pixels_to_canonical
from sim2d3d.perturb import camera
from sim2d3d.perturb.axis import axis_rng
from sim2d3d.pipeline.episode import run_episode
from sim2d3d.pipeline.observe import build_for, make_task_for, prepare

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

SMALL = ["render.width=160", "render.height=120"]
CAMERA_FIELDS = {"cam_pos", "cam_quat", "cam_fovy"}


def _cfg(scene, seed, *more):
    return load_config([f"scene={scene}", f"seed={seed}", *SMALL, *more])


def _record(scene, seed, *more, small=True):
    cfg = _cfg(scene, seed, *more) if small else load_config([f"scene={scene}", f"seed={seed}", *more])
    d = run_episode(cfg, pictures=False).result.to_dict()
    d.pop("timings_s")
    return d


def _opencv_px(points_world, K, T_world_cam):
    """Pixels of world points by cv2.projectPoints (OpenCV's own model, no distortion)."""
    T_cam_world = np.linalg.inv(T_world_cam)
    rvec, _ = cv2.Rodrigues(T_cam_world[:3, :3])
    px, _ = cv2.projectPoints(np.asarray(points_world, float).reshape(-1, 1, 3), rvec, T_cam_world[:3, 3], K, None)
    return px.reshape(-1, 2)


@pytest.mark.parametrize("scene", ["push_to_target", "open_drawer"])
def test_level_zero_is_the_unperturbed_episode(scene):
    plain = _record(scene, 41)
    assert _record(scene, 41, "perturb.camera=0") == plain and plain["perturbation"] == []


def test_a_level_moves_the_camera_by_the_recorded_values_and_nothing_else():
    base, hit = prepare(_cfg("open_drawer", 5001)), prepare(_cfg("open_drawer", 5001, "perturb.camera=2"))
    try:
        (p,) = hit.episode.perturbation
        v = p.values
        assert p.axis == "camera" and p.level == 2 and "level" not in v
        assert camera.AZIMUTH_DEG[1] <= abs(v["azimuth_deg"]) <= camera.AZIMUTH_DEG[2]
        assert camera.ELEVATION_DEG[1] <= abs(v["elevation_deg"]) <= camera.ELEVATION_DEG[2]
        assert camera.DISTANCE_FRAC[1] <= abs(v["distance_scale"] - 1) <= camera.DISTANCE_FRAC[2]
        assert camera.FOVY_DEG[1] <= abs(v["fovy_change_deg"]) <= camera.FOVY_DEG[2]
        # the new camera, from its pose as rendered (OpenCV axes), about the old one's look-at point
        d0 = camera_view("near").distance()
        T0, T1 = base.T_world_cam, hit.T_world_cam
        lookat = T0[:3, 3] + d0 * T0[:3, 2]
        off0, off1 = T0[:3, 3] - lookat, T1[:3, 3] - lookat
        az = np.degrees(np.arctan2(off1[1], off1[0]) - np.arctan2(off0[1], off0[0]))
        el = np.degrees(np.arcsin(off1[2] / np.linalg.norm(off1)) - np.arcsin(off0[2] / np.linalg.norm(off0)))
        assert az == pytest.approx(v["azimuth_deg"], abs=1e-6) and el == pytest.approx(v["elevation_deg"], abs=1e-6)
        assert np.linalg.norm(off1) / np.linalg.norm(off0) == pytest.approx(v["distance_scale"], abs=1e-9)
        np.testing.assert_allclose(T1[:3, 2], -off1 / np.linalg.norm(off1), atol=1e-9)  # still looks at it
        assert abs(T1[2, 0]) < 1e-9  # no roll: the image x axis stays horizontal
        np.testing.assert_allclose(T1[:3, 3], v["pos_m"], atol=1e-4)
        fovy = np.degrees(2 * np.arctan(60 / hit.K[1, 1]))
        assert fovy == pytest.approx(53.0 + v["fovy_change_deg"]) and fovy == pytest.approx(v["fovy_deg"], abs=1e-3)
        # nothing else: the instruction, every other model field, the state
        assert hit.episode.instruction == base.episode.instruction
        assert repr(hit.episode.state) == repr(base.episode.state)
        cid = mujoco.mj_name2id(base.episode.model, mujoco.mjtObj.mjOBJ_CAMERA, "near")
        for name in dir(base.episode.model):
            a = getattr(base.episode.model, name)
            if isinstance(a, np.ndarray):
                b = getattr(hit.episode.model, name)
                if name in CAMERA_FIELDS:
                    a, b = np.delete(a, cid, axis=0), np.delete(b, cid, axis=0)
                assert np.array_equal(a, b), name
        for name in ("qpos", "qvel", "xpos", "xquat", "geom_xpos", "geom_xmat", "ctrl", "act"):
            assert np.array_equal(getattr(base.episode.data, name), getattr(hit.episode.data, name)), name
        assert not np.array_equal(base.ground_truth.box, hit.ground_truth.box)
    finally:
        base.renderer.close()
        hit.renderer.close()


@pytest.mark.parametrize("scene,seed", [("put_in_bowl", 5003), ("press_button", 5004)])
def test_the_ground_truth_follows_the_camera(scene, seed):
    base, hit = prepare(_cfg(scene, seed)), prepare(_cfg(scene, seed, "perturb.camera=3"))
    try:
        ep, gt, size = hit.episode, hit.ground_truth, hit.image_size
        geoms = hit.task.affordance_for(ep)
        corners = camera.box_corners_world(ep.model, ep.data, geoms)
        centre = np.mean(ep.data.geom_xpos[list(geoms)], axis=0)
        for prep, follows in ((hit, True), (base, False)):
            px = _opencv_px(np.vstack([corners, centre]), hit.K, prep.T_world_cam)
            box = pixels_to_canonical(np.vstack([px[:-1].min(0), px[:-1].max(0)]), size).ravel()
            inside = (box[:2] - 10 <= gt.box[:2]).all() and (gt.box[2:] <= box[2:] + 10).all()
            c = pixels_to_canonical(px[-1:], size)[0]
            hit_box = gt.box[0] <= c[0] <= gt.box[2] and gt.box[1] <= c[1] <= gt.box[3]
            assert (inside and hit_box) == follows, (scene, follows, box, gt.box, c)
        # the trace's ends are the expert path's ends seen by the perturbed camera
        path = hit.expert.trace_world
        ends = pixels_to_canonical(_opencv_px(np.asarray(path)[[0, -1]], hit.K, hit.T_world_cam), size)
        np.testing.assert_allclose(gt.trace[[0, -1]], ends, atol=1e-6)
        # the task objects are whole in the image: none of their pixels on its border
        seg = hit.frames.seg
        border = np.concatenate([seg[0], seg[-1], seg[:, 0], seg[:, -1]])
        assert not np.isin(border, camera.task_object_geoms(hit.task, ep)).any()
    finally:
        base.renderer.close()
        hit.renderer.close()


SEED_CUT = 5004  # an open_drawer seed whose first level-1 draws cut its cabinet (found on the dev seeds)


def test_a_draw_that_cuts_a_task_object_is_redrawn():
    cfg = _cfg("open_drawer", SEED_CUT)
    task = make_task_for(cfg)
    ep = build_for(task, cfg)
    m = ep.model
    cid = m.camera("near").id
    base = camera.orbit_of(m.cam_pos[cid], m.cam_quat[cid], float(m.cam_fovy[cid]), camera_view("near").distance())
    corners = camera.box_corners_world(m, ep.data, camera.task_object_geoms(task, ep))

    def cut(values):  # independently: OpenCV's projection of the corners leaves the image (1 % margin)
        o = camera.moved(base, values)
        px = _opencv_px(corners, intrinsics(o.fovy_deg, 640, 480), T_world_cam_look_at(o.pos_world(), o.lookat_world))
        return bool((px < [6.4, 4.8]).any() or (px > [633.6, 475.2]).any())

    assert not cut({"azimuth_deg": 0, "elevation_deg": 0, "distance_scale": 1, "fovy_change_deg": 0})
    assert cut({"azimuth_deg": 0, "elevation_deg": 0, "distance_scale": 0.5, "fovy_change_deg": -20})
    rng = axis_rng(SEED_CUT, "camera")
    draws = [camera.draw(1, rng) for _ in range(camera.MAX_TRIES)]
    values = camera.apply(task, ep, dict(draws[0]), _after_one(SEED_CUT, 1))
    n = values["redraws"]
    assert n > 0 and values["in_view"]  # this seed's cabinet is cut by its first level-1 draws
    assert all(cut(d) for d in draws[:n]) and not cut(draws[n])
    assert {k: values[k] for k in draws[n] if k != "level"} == {k: v for k, v in draws[n].items() if k != "level"}


def test_no_draw_fits_keeps_the_last_and_says_so(monkeypatch):
    cfg = _cfg("push_to_target", 5002)
    task = make_task_for(cfg)
    ep = build_for(task, cfg)
    monkeypatch.setattr(camera, "IN_VIEW_MARGIN", 0.45)  # nothing fits in the image's central tenth
    rng = axis_rng(5002, "camera")
    draws = [camera.draw(3, rng) for _ in range(camera.MAX_TRIES)]
    values = camera.apply(task, ep, dict(draws[0]), _after_one(5002, 3))
    assert values["redraws"] == camera.MAX_TRIES - 1 and values["in_view"] is False
    assert values["azimuth_deg"] == draws[-1]["azimuth_deg"] and values["fovy_change_deg"] == draws[-1]["fovy_change_deg"]


def _after_one(seed, level):
    """The camera axis's generator after its first draw (as `perturbed_build` hands it to `apply`)."""
    rng = axis_rng(seed, "camera")
    camera.draw(level, rng)
    return rng


@pytest.mark.parametrize("scene,seed", [("open_door", 5010), ("put_both_in_bowl", 5011), ("drawer_then_place", 5012)])
def test_expert_and_oracle_succeed_at_level_three(scene, seed):
    for policy in ("expert", "oracle"):  # at the default render size (160 x 120 is too coarse for some answers)
        d = _record(scene, seed, "perturb.camera=3", f"policy={policy}", small=False)
        assert d["success"], (scene, seed, policy, d["failure"])
        assert d["perturbation"][0]["values"]["in_view"]


def test_reproducible_and_levels_grow_on_the_same_draws():
    a = _record("wipe_table", 5005, "perturb.camera=3")
    assert a == _record("wipe_table", 5005, "perturb.camera=3")
    vals = [camera.draw(k, axis_rng(7, "camera")) for k in (1, 2, 3)]
    for key in ("azimuth_deg", "elevation_deg", "fovy_change_deg"):
        assert abs(vals[0][key]) < abs(vals[1][key]) < abs(vals[2][key])
        assert len({np.sign(v[key]) for v in vals}) == 1
    assert abs(vals[0]["distance_scale"] - 1) < abs(vals[1]["distance_scale"] - 1) < abs(vals[2]["distance_scale"] - 1)


def test_placement_keeps_the_camera_in_the_room_and_off_the_vertical():
    view = camera_view("near")
    o = camera.orbit_of(view.pos, look_at_quat(view.pos, view.lookat), view.fovy, view.distance())
    np.testing.assert_allclose(o.lookat_world, view.lookat, atol=1e-9)
    np.testing.assert_allclose(o.pos_world(), view.pos, atol=1e-9)
    assert camera.placement_ok(o)
    assert not camera.placement_ok(o._replace(elevation_deg=85.0))  # (almost) straight down
    assert not camera.placement_ok(o._replace(elevation_deg=2.0))  # level with the table
    assert not camera.placement_ok(o._replace(distance_m=4.0))  # through the back wall
    for name in ("front", "near", "side"):  # every named view's strongest offsets stay placeable
        v = camera_view(name)
        o = camera.orbit_of(v.pos, look_at_quat(v.pos, v.lookat), v.fovy, v.distance())
        for sa, se, sd, sf in itertools.product((-1, 1), repeat=4):
            worst = {"azimuth_deg": sa * camera.AZIMUTH_DEG[-1], "elevation_deg": se * camera.ELEVATION_DEG[-1],
                     "distance_scale": 1 + sd * camera.DISTANCE_FRAC[-1], "fovy_change_deg": sf * camera.FOVY_DEG[-1]}
            assert camera.placement_ok(camera.moved(o, worst)), (name, worst)


def test_a_jittered_camera_orbits_the_point_it_looks_at():
    jit = ["scene.camera_jitter=true"]
    base, hit = prepare(_cfg("put_in_bowl", 5006, *jit)), prepare(_cfg("put_in_bowl", 5006, *jit, "perturb.camera=1"))
    try:
        view = camera_view("near")
        T0, T1 = base.T_world_cam, hit.T_world_cam
        shift = T0[:3, 3] - np.asarray(view.pos)
        assert np.linalg.norm(shift) > 1e-3  # the jitter moved the camera (it keeps its orientation)
        lookat = T0[:3, 3] + view.distance() * T0[:3, 2]
        np.testing.assert_allclose(lookat, np.asarray(view.lookat) + shift, atol=1e-6)
        to_lookat = lookat - T1[:3, 3]
        np.testing.assert_allclose(T1[:3, 2], to_lookat / np.linalg.norm(to_lookat), atol=1e-9)
        d = np.linalg.norm(to_lookat) / view.distance()
        assert d == pytest.approx(hit.episode.perturbation[0].values["distance_scale"], abs=1e-9)
    finally:
        base.renderer.close()
        hit.renderer.close()


def _ray_scene():
    import mujoco

    spec = mujoco.MjSpec()
    body = spec.worldbody.add_body(name="target", pos=[1.0, 0, 0])
    body.add_geom(name="target", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.05, 0, 0], group=2)
    wall = spec.worldbody.add_body(name="wall", pos=[0.5, 0, 0])
    wall.add_geom(name="wall", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.01, 0.05, 0.05], group=2)
    ghost = spec.worldbody.add_body(name="ghost", pos=[0.5, 0.3, 0])
    ghost.add_geom(name="ghost", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.01, 0.05, 0.05], group=3)  # collision only
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data, model.geom("target").id


def test_hidden_points_are_those_behind_something_drawn_that_is_not_the_object_itself():
    model, data, own = _ray_scene()
    cam = np.zeros(3)
    centre, beside, behind_ghost = [1.0, 0, 0], [1.0, 0.6, 0], [1.0, 0.6, 0]
    assert camera.hidden_points(model, data, cam, [centre], [own]) == 1  # the wall stands in the way
    assert camera.hidden_points(model, data, cam + [0, 0.2, 0], [centre], [own]) == 0  # seen past the wall
    # a point inside the object is seen on its own surface, however deep inside
    assert camera.hidden_points(model, data, cam + [0, 0.2, 0], [[1.03, 0.0, 0.0]], [own]) == 0
    # a collision-only geom hides nothing (the image does not draw it); a point in the open is seen
    assert camera.hidden_points(model, data, cam, [[1.0, 0.6, 0.0]], [own]) == 0
    assert camera.hidden_points(model, data, cam, [beside, behind_ghost, centre], [own]) == 1
    # brute force: a point is hidden exactly when the segment crosses the wall's box
    rng = np.random.default_rng(0)
    for p in rng.uniform([0.7, -0.3, -0.2], [1.3, 0.3, 0.2], size=(200, 3)):
        t = (0.5 - 0.01) / p[0]  # where the segment enters the wall's front face (x = 0.49)
        hit = abs(t * p[1]) <= 0.05 and abs(t * p[2]) <= 0.05
        assert camera.hidden_points(model, data, cam, [p], [own]) == int(hit), p
