"""The slide family and skill (sim2d3d.families.slide, sim2d3d.skills.slide) and the library's slide_box:
the rail against the model's slide joint and the picture (the knob projected through the compiled
camera), the bands against the lid's opening set directly, the expert's line, the skill's straight path,
the generated object file."""

from __future__ import annotations

import runpy

import mujoco
import numpy as np
import pytest

from sim2d3d.paths import assets_dir
from sim2d3d.skills.slide import slide_path
from sim2d3d.skills.turn import TurnParams
from sim2d3d.tasks.registry import make_task

BOX_DIR = assets_dir() / "objects" / "slide_box"


def test_the_committed_object_file_is_the_generators_output():
    assert (BOX_DIR / "object.yaml").read_text() == runpy.run_path(str(BOX_DIR / "generate.py"))["text"]()


def _image_uv(ep, xyz) -> np.ndarray:
    """Image-plane coordinates (right, up) of a world point in the episode's camera (the compiled pose)."""
    m, d = ep.model, ep.data
    cam = m.camera(ep.camera).id
    v = d.cam_xmat[cam].reshape(3, 3).T @ (np.asarray(xyz, float) - d.cam_xpos[cam])
    return v[:2] / -v[2]


def _set(ep, q: float) -> np.ndarray:
    """The lid at opening q [m]; the knob's world position then."""
    ep.data.qpos[ep.state.qpos_adr] = q
    mujoco.mj_forward(ep.model, ep.data)
    return ep.data.geom_xpos[ep.state.knob.collider].copy()


def test_the_lid_opens_along_the_rail_across_the_picture_and_the_open_band_is_in_metres():
    task = make_task("slide_lid_open")
    c = task.config
    for seed in (5000, 5001):
        ep = task.build(seed)
        assert ep.state.start_q == 0.0 and not task.evaluate(ep).success
        k0 = _set(ep, 0.0)
        k1 = _set(ep, c.travel_m)
        assert np.allclose(k1[:2] - k0[:2], c.travel_m * ep.state.rail_xy, atol=1e-9) and abs(k1[2] - k0[2]) < 1e-9
        du, dv = _image_uv(ep, k1) - _image_uv(ep, k0)
        assert abs(du) > 2 * abs(dv)  # it slides across the picture, as the rail was drawn
        _set(ep, c.open_fraction * c.travel_m + 0.002)
        assert task.evaluate(ep).success
        _set(ep, c.open_fraction * c.travel_m - 0.002)
        out = task.evaluate(ep)
        assert not out.success and 0.9 < out.measure < 1.0


def test_the_shut_task_starts_open_in_its_band_and_counts_shut_within_its_tolerance():
    task = make_task("slide_lid_shut")
    c = task.config
    lo, hi = np.multiply(c.start_fraction, c.travel_m)
    for seed in (5000, 5001):
        ep = task.build(seed)
        assert lo <= ep.state.start_q <= hi and float(ep.data.qpos[ep.state.qpos_adr]) == ep.state.start_q
        assert not task.evaluate(ep).success
        _set(ep, c.closed_m - 0.002)
        assert task.evaluate(ep).success
        _set(ep, c.closed_m + 0.002)
        assert not task.evaluate(ep).success
        _set(ep, 0.0)
        ep.data.qpos[ep.state.clutter.qpos_adr[0] + 1] += c.others_max_m + 0.01  # clutter shoved across y
        out = task.evaluate(ep)
        assert not out.success and out.details["clutter_bumped"]


@pytest.mark.parametrize("scene", ["slide_lid_open", "slide_lid_shut"])
def test_the_expert_line_runs_from_the_knob_along_the_rail_to_its_goal(scene):
    task = make_task(scene)
    c = task.config
    ep = task.build(5003)
    path = task.expert(ep).trace_world
    mujoco.mj_forward(ep.model, ep.data)
    assert len(path) == 2 and np.allclose(path[0, :2], ep.data.geom_xpos[ep.state.knob.collider, :2], atol=1e-9)
    goal = c.expert_fraction * c.travel_m if c.to == "open" else -c.push_past_m
    assert np.allclose(path[1, :2] - path[0, :2], (goal - ep.state.start_q) * ep.state.rail_xy, atol=1e-9)


def test_the_skill_slides_along_the_chord_however_the_trace_bows():
    p = TurnParams()
    t = np.linspace(0, 1, 7)
    pts = np.column_stack([0.45 + 0.1 * t, 0.02 * np.sin(np.pi * t), np.full(7, 0.09 + 0.01 * t)])
    path, tangents, kind = slide_path(pts, p)
    assert kind == "line" and np.allclose(path, [[0.45, 0.0, 0.09], [0.55, 0.0, 0.09]], atol=1e-12)
    assert np.allclose(tangents, [[1.0, 0.0, 0.0]] * 2)
    assert slide_path(pts[[2, 2]], p)[2] == "none"
