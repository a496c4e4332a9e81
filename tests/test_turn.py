"""The turn family and skill (sim2d3d.families.turn, sim2d3d.skills.turn) and the library's mixer tap:
the side read against the picture (the knob projected through the compiled camera), the success band
against the hinge angle set directly, the clutter rule, the skill's arc fit, the generated object file,
and the appearance perturbation of the moved part (the turn and slide families share it)."""

from __future__ import annotations

import runpy

import mujoco
import numpy as np
import pytest

from sim2d3d.paths import assets_dir
from sim2d3d.skills.turn import TurnParams, turn_path, turn_yaws
from sim2d3d.tasks.registry import make_task

TAP_DIR = assets_dir() / "objects" / "mixer_tap"


def test_the_committed_object_file_is_the_generators_output():
    assert (TAP_DIR / "object.yaml").read_text() == runpy.run_path(str(TAP_DIR / "generate.py"))["text"]()


def _image_u(ep, xyz) -> float:
    """The image-right coordinate of a world point in the episode's camera (the compiled model's pose)."""
    m, d = ep.model, ep.data
    cam = m.camera(ep.camera).id
    R = d.cam_xmat[cam].reshape(3, 3)  # columns: the camera's x (image right), y (up), z (backwards)
    v = R.T @ (np.asarray(xyz, float) - d.cam_xpos[cam])
    return float(v[0] / -v[2])


def _set_turn(ep, task, deg: float) -> None:
    s = ep.state
    ep.data.qpos[s.qpos_adr] = s.start_q + s.sign * np.radians(deg)
    mujoco.mj_forward(ep.model, ep.data)


@pytest.mark.parametrize("scene, side", [("turn_faucet_left", "left"), ("turn_faucet_right", "right")])
def test_the_side_is_where_the_knob_goes_in_the_picture_and_the_band_is_in_degrees(scene, side):
    task = make_task(scene)
    for seed in (5000, 5001):
        ep = task.build(seed)
        assert task.config.side == side and f"to the {side}" in ep.instruction
        knob = ep.state.knob.grip.collider
        mujoco.mj_forward(ep.model, ep.data)
        u0 = _image_u(ep, ep.data.geom_xpos[knob])
        assert not task.evaluate(ep).success  # the lever starts at its rest
        _set_turn(ep, task, task.config.turn_deg + 1.0)
        u1 = _image_u(ep, ep.data.geom_xpos[knob])
        assert (u1 > u0) == (side == "right") and abs(u1 - u0) > 0.02
        assert task.evaluate(ep).success
        _set_turn(ep, task, task.config.turn_deg - 1.0)
        assert not task.evaluate(ep).success
        _set_turn(ep, task, -(task.config.turn_deg + 10.0))  # as far the other way
        out = task.evaluate(ep)
        assert not out.success and out.measure == 0.0 and out.details["turned_deg"] < 0


def test_clutter_moved_past_its_band_fails_a_turned_lever():
    task = make_task("turn_faucet_left")
    ep = task.build(5003)
    s = ep.state
    assert len(s.clutter.qpos_adr)
    _set_turn(ep, task, 60.0)
    assert task.evaluate(ep).success
    ep.data.qpos[s.clutter.qpos_adr[0]] += task.config.others_max_m + 0.01
    out = task.evaluate(ep)
    assert not out.success and out.details["clutter_bumped"] and out.measure == 0.0


def test_the_expert_arc_is_the_knob_on_its_circle_about_the_hinge():
    task = make_task("turn_faucet_right")
    ep = task.build(5004)
    path = task.expert(ep).trace_world
    k = ep.state.knob
    assert np.allclose(np.hypot(*(path[:, :2] - k.hinge_xy).T), k.radius_m, atol=1e-9)
    mujoco.mj_forward(ep.model, ep.data)
    assert np.allclose(path[0, :2], ep.data.geom_xpos[k.grip.collider, :2], atol=1e-9)  # it starts at the knob
    turned = np.degrees(abs(np.angle(np.exp(1j * np.subtract(*np.arctan2(*(path[[-1, 0], :2] - k.hinge_xy).T[::-1]))))))
    assert turned == pytest.approx(task.config.expert_turn_deg, abs=1e-6)


def test_the_skill_fits_the_knobs_circle_and_a_straight_trace_is_a_line():
    p = TurnParams()
    rng = np.random.default_rng(0)
    for _ in range(20):
        c, r = rng.uniform(0.3, 0.6, 2), rng.uniform(0.06, 0.15)
        a0 = rng.uniform(-np.pi, np.pi)
        a = a0 + np.sign(rng.uniform(-1, 1)) * np.radians(np.linspace(0, rng.uniform(40, 90), 6))
        pts = np.column_stack([c[0] + r * np.cos(a), c[1] + r * np.sin(a), np.full(6, 0.13)])
        path, tangents, kind = turn_path(pts + rng.normal(0, 5e-4, pts.shape) * [1, 1, 0], p)
        assert kind == "arc"
        assert np.allclose(np.hypot(*(path[:, :2] - c).T), r, atol=4e-3)
        assert np.allclose(path[[0, -1], :2], pts[[0, -1], :2], atol=4e-3)
        step = np.diff(path[:, :2], axis=0)
        assert np.all(np.einsum("ij,ij->i", step, tangents[:-1, :2]) > 0)  # the tangents point along the turn
        yaw = turn_yaws(tangents)
        assert abs(yaw[0]) <= np.pi / 2 + 1e-9 and np.all(np.abs(np.diff(yaw)) < 0.2)  # no wrist flip on the way
    line = np.array([[0.5, 0.0, 0.13], [0.5, 0.05, 0.13], [0.5, 0.1, 0.13]])
    assert turn_path(line, p)[2] == "line"
    assert turn_path(line[[0, 0]], p)[2] == "none"


@pytest.mark.parametrize("scene, part", [("turn_faucet_right", "lever"), ("slide_lid_open", "lid")])
def test_appearance_recolours_the_moved_part_and_names_it_by_its_colour(scene, part):
    """The turn and slide families' plan (perturb.appearance_scenes._moved_part)."""
    from sim2d3d.config import load_config
    from sim2d3d.pipeline.observe import build_for, make_task_for

    plain_cfg = load_config([f"scene={scene}", "seed=5005"])
    task = make_task_for(plain_cfg)
    plain = build_for(task, plain_cfg)
    cfg = load_config([f"scene={scene}", "seed=5005", "perturb.appearance=3"])
    ep = build_for(make_task_for(cfg), cfg)
    (o,) = ep.perturbation[0].values["objects"]
    assert o["object"] == part and o["to"] != o["from"]
    assert plain.instruction.count(f" {part} ") == 1
    assert ep.instruction == plain.instruction.replace(f" {part} ", f" {o['to']} {part} ")
    (mat,) = o["materials"]
    m = ep.model.material(mat).id
    on_part = {int(ep.model.geom_matid[g]) for g in next(x for x in task.scene_objects(plain) if x.name == part).geom_ids}
    assert m in on_part
    tex = int(ep.model.mat_texid[m, mujoco.mjtTextureRole.mjTEXROLE_RGB])
    if tex < 0:
        assert not np.allclose(ep.model.mat_rgba[m], plain.model.mat_rgba[m])
    else:  # a textured material: its texture's bytes are redrawn, every other texture's kept
        a, n = ep.model.tex_adr, ep.model.tex_height * ep.model.tex_width * ep.model.tex_nchannel
        redrawn = [t for t in range(ep.model.ntex) if not np.array_equal(
            ep.model.tex_data[a[t]:a[t] + n[t]], plain.model.tex_data[a[t]:a[t] + n[t]])]
        assert redrawn == [tex]
    assert set(np.flatnonzero(np.any(ep.model.mat_rgba != plain.model.mat_rgba, axis=1))) <= {m}
