"""press_button dressed from the object library: the panel is the library's `button_panel` re-laid
per seed (its housing, bezels, legend plates and domed caps), the clutter is library objects, the
instruction uses the library's words and names a repeated colour by its place as the cameras see it,
and the press is the same sprung, thresholded physics as before."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from answers import FixedAnswer, default_answer
from sim2d3d.config import load_config
from sim2d3d.library import catalog
from sim2d3d.pipeline import run_episode
from sim2d3d.render.renderer import SceneRenderer
from sim2d3d.tasks import palette
from sim2d3d.tasks.button_panel import library_pieces
from sim2d3d.tasks.groundtruth import box_from_segmentation
from sim2d3d.tasks.registry import make_task

SEEDS = range(6)


@pytest.fixture(scope="module")
def episodes():
    task = make_task("press_button")
    return task, [task.build(s) for s in SEEDS]


def _root_geoms(m, body: str) -> list[int]:
    bid = m.body(body).id
    return [g for g in range(m.ngeom) if m.body_rootid[m.geom_bodyid[g]] == bid]


def test_every_object_is_a_library_object(episodes):
    _, eps = episodes
    lib = catalog.load("button_panel")
    for ep in eps:
        m, s = ep.model, ep.state
        panel = _root_geoms(m, "panel")
        assert panel and all(m.geom(g).name.startswith("panel/") for g in panel)  # built by the catalog
        n = len(s.colors)
        assert sum(m.geom_group[g] == catalog.VISUAL_GROUP for g in panel) == 1 + 3 * n  # housing; a bezel, a plate, a cap per button
        assert [m.body(b).name for b in s.button_body_ids] == [f"panel/button{k}" for k in range(n)]
        for k in range(n):  # no bare primitive named after a button or the panel
            assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"button{k}") < 0
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "panel") < 0
        for p in s.distractors:
            assert p.shape in catalog.names() and catalog.load(p.shape).category not in ("button", "button panel")
            assert all(m.geom(g).name.startswith(f"{p.name}/") for g in _root_geoms(m, p.name))
        assert lib.parts[0].category == "button" and lib.category == "button panel"


def test_the_instruction_uses_the_librarys_words(episodes):
    _, eps = episodes
    lib = catalog.load("button_panel")
    for ep in eps:
        s = ep.state
        colour = s.colors[s.target]
        assert ep.instruction == f"Press the {ep.attributes['button']} on the panel"
        words = ep.attributes["button"].split()
        assert words[-1] == lib.parts[0].category and "panel" in lib.nouns and colour in palette.COLORS
        assert words[-2] == colour == ep.attributes["color"]
        assert (len(words) == 3) == (s.colors.count(colour) == 2)  # a place word only for a repeated colour
    assert len({ep.state.colors[ep.state.target] for ep in eps}) >= 3  # colours vary with the seed


def _cap_centre_px(ep, k: int, camera: str) -> float:
    """Image x [px] of button k's cap, from the segmentation of a render from `camera`."""
    task = make_task("press_button", repeat_color_p=1.0, n_buttons=(4, 4))
    view = task.build(ep.seed, camera=camera)
    ids = [view.model.geom(f"panel/button{k}/visual0").id]
    with SceneRenderer(view.model, 320, 240) as r:
        seg = r.render_all(view.data, view.camera, rgb=False).seg
    cols = np.nonzero(np.isin(seg, ids))[1]
    assert cols.size > 5
    return float(cols.mean())


def test_a_repeated_colour_is_named_left_or_right_as_the_cameras_see_it():
    task = make_task("press_button", repeat_color_p=1.0, n_buttons=(4, 4))
    named = {}
    for seed in range(40):
        ep = task.build(seed)
        s = ep.state
        same = [k for k, c in enumerate(s.colors) if c == s.colors[s.target]]
        assert len(set(s.colors)) == 3
        if len(same) == 2:
            named.setdefault(ep.attributes["button"].split()[0], (ep, same))
        if len(named) == 2:
            break
    assert set(named) == {"left", "right"}
    for place, (ep, same) in named.items():
        for camera in ("front", "near"):
            x = [_cap_centre_px(ep, k, camera) for k in same]
            meant = same[0] if place == "left" else same[1]
            assert ep.state.target == meant and x[0] < x[1]  # lower in the row: further left in the picture


def test_the_caps_stand_in_their_bezels_and_spring_as_configured(episodes):
    task, eps = episodes
    c, pieces = task.config, library_pieces()
    for ep in eps:
        m, d, s = ep.model, ep.data, ep.state
        mujoco.mj_forward(m, d)
        for k, b in enumerate(s.button_body_ids):
            cap = m.geom(f"panel/button{k}/visual0")
            verts = m.mesh_vert[m.mesh_vertadr[cap.dataid[0]]:][:m.mesh_vertnum[cap.dataid[0]]]
            world = d.geom_xpos[cap.id] + verts @ d.geom_xmat[cap.id].reshape(3, 3).T
            assert world[:, 2].max() == pytest.approx(s.panel_height + c.protrusion_m, abs=1e-6)  # the dome's apex
            r_cap = np.hypot(*(world[:, :2] - d.xpos[b, :2]).T).max()
            assert c.button_radius[0] - 1e-6 <= r_cap <= c.button_radius[1] + 1e-6
            bezel = np.asarray(pieces.bezel.args["profile_rz"])[:, 0].min() * r_cap / pieces.cap_radius_m
            assert r_cap < bezel  # the cap slides inside its ring
            j = m.body(b).jntadr[0]
            assert m.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE and m.jnt_stiffness[j] == c.stiffness
            assert m.jnt_range[j].tolist() == [-c.travel_m, 0.0] and m.qpos_spring[m.jnt_qposadr[j]] == c.preload_m
            assert m.dof_damping[m.body(b).dofadr[0]] == c.damping
        assert set(ep.affordance_geom_ids) == {m.geom(f"panel/button{s.target}/visual0").id}


def test_the_affordance_box_is_the_named_caps_visible_mesh(episodes):
    _, eps = episodes
    for ep in eps[:3]:
        with SceneRenderer(ep.model, 320, 240) as r:
            seg = r.render_all(ep.data, ep.camera, rgb=False).seg
        mask = np.isin(seg, list(ep.affordance_geom_ids))
        rows, cols = np.flatnonzero(mask.any(1)), np.flatnonzero(mask.any(0))
        assert mask.sum() > 10
        assert np.array_equal(box_from_segmentation(seg, ep.affordance_geom_ids),
                              [cols[0], rows[0], cols[-1] + 1, rows[-1] + 1])
        assert not any(ep.model.geom_group[g] == catalog.COLLISION_GROUP for g in np.unique(seg[seg >= 0]))


@pytest.mark.parametrize("policy", ["expert", "oracle"])
def test_expert_and_oracle_press_the_named_button(policy):
    for seed in (1, 2):
        r = run_episode(load_config(["scene=press_button", f"seed={seed}", f"policy={policy}"]), pictures=False).result
        assert r.success, (policy, seed, r.failure)


def test_an_answer_that_stays_above_the_panel_presses_nothing():
    def stay(req):
        gt = req.ground_truth
        return default_answer(gt.box, [gt.trace[0]] * 3)

    r = run_episode(load_config(["scene=press_button", "seed=1"]), policy=FixedAnswer(stay), pictures=False).result
    assert not r.success and r.outcome["max_travel_m"] == [0.0] * len(r.outcome["colors"])


def test_bad_choices_are_one_clear_error():
    from scenes.press_button.task import PressButtonConfig

    for kw, msg in ((dict(colors=("red", "blue")), "colors must be 4\\+ distinct"),
                    (dict(colors=("red", "blue", "teal", "green")), "palette colours"),
                    (dict(n_buttons=(0, 3)), "n_buttons must be"),
                    (dict(repeat_color_p=1.5), "repeat_color_p"),
                    (dict(panel_finishes=("wood",)), "panel_finishes"),
                    (dict(threshold_m=0.02), "threshold_m"),
                    (dict(instruction="Press the {color} button"), "only the field"),
                    (dict(distractor_objects=("rock",)), "distractor_objects must name")):
        with pytest.raises(ValueError, match=msg):
            PressButtonConfig(**kw)
