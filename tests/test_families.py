"""Task families and tasks declared as data (sim2d3d.families): the relation predicates against
independent geometry, every declared task once (cheap: small renders, one seed), the registry's data
path (a task added from a folder outside the repo, the docs' example), and a declared config's checks."""

from __future__ import annotations

import os
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from answers import FixedAnswer, default_answer
from sim2d3d.camera.views import CAMERA_VIEWS
from sim2d3d.config import ConfigError, load_config
from sim2d3d.families import relations as rel
from sim2d3d.families.declared import declare
from sim2d3d.families.supports import region_of
from sim2d3d.pipeline import run_episode
from sim2d3d.tasks import registry
from sim2d3d.tasks.registry import declared_names, make_task, scene_names, task_class

SMALL = ["render.width=160", "render.height=120"]
DOCS = Path(__file__).resolve().parents[1] / "docs" / "tasks.md"
ENV_AT_START = os.environ.get(registry.SCENES_ENV)


# --- the relations, against independent geometry -----------------------------------------------------

def test_edge_gap_is_the_brute_force_distance_from_the_disc_to_the_rectangle():
    rng = np.random.default_rng(0)
    for _ in range(200):
        c, half, yaw = rng.uniform(-0.2, 0.2, 2), rng.uniform(0.01, 0.08, 2), rng.uniform(-np.pi, np.pi)
        ref, r = rng.uniform(-0.3, 0.3, 2), rng.uniform(0.02, 0.1)
        u, v = np.meshgrid(np.linspace(-1, 1, 81), np.linspace(-1, 1, 81))
        pts = c + np.stack([u.ravel() * half[0], v.ravel() * half[1]], 1) @ rel.rot(yaw).T  # the filled rectangle
        brute = float(np.min(np.hypot(*(pts - ref).T))) - r
        assert rel.edge_gap(c, yaw, half, ref, r) == pytest.approx(brute, abs=2 * max(half) / 80 + 1e-9)


def test_in_region_agrees_with_the_region_drawn_in_the_reference_frame():
    rng = np.random.default_rng(1)
    for obj in ("bowl_white", "basket", "tray", "coaster_felt"):
        region = region_of(obj)
        ref, yaw = rng.uniform(-0.2, 0.2, 2), rng.uniform(-np.pi, np.pi)
        for p in rng.uniform(-0.35, 0.35, (300, 2)):
            d = p - ref
            local = np.array([np.cos(yaw) * d[0] + np.sin(yaw) * d[1], -np.sin(yaw) * d[0] + np.cos(yaw) * d[1]])
            local -= region.centre
            inside = (np.hypot(*local) <= region.radius) if region.radius > 0 else bool(
                np.all(np.abs(local) <= region.half))
            assert rel.in_region(p, region, ref, yaw) == inside


def _pixel(camera: str, xyz) -> tuple[float, float]:
    """Where a world point lands in the named camera's image (pinhole; u right, and its depth)."""
    view = CAMERA_VIEWS[camera]
    x = np.asarray(view.xyaxes()[:3], float)
    y = np.asarray(view.xyaxes()[3:], float)
    z = np.cross(x, y)  # the camera looks along -z
    d = np.asarray(xyz, float) - np.asarray(view.pos, float)
    return float(d @ x) / float(-(d @ z)), float(np.linalg.norm(d))


@pytest.mark.parametrize("camera", ["near", "front"])
def test_side_relations_read_as_the_picture_shows_them(camera):
    """An item the band calls left of / right of the reference is left / right of it in the image;
    in front of / behind: nearer / farther from the camera; the four bands never overlap."""
    rng = np.random.default_rng(2)
    bands, n = rel.Bands(), {r: 0 for r in rel.SIDE_RELATIONS}
    axes = {r: rel.view_axis(camera, r) for r in rel.SIDE_RELATIONS}
    for _ in range(4000):
        ref = np.array([rng.uniform(0.42, 0.62), rng.uniform(-0.2, 0.2)])
        item = ref + rng.uniform(-0.3, 0.3, 2)
        radius = rng.uniform(0.03, 0.1)
        held = [r for r in rel.SIDE_RELATIONS if rel.side_holds(rel.side_of(item, ref, radius, axes[r]), bands)]
        assert len(held) <= 1
        if not held:
            continue
        n[held[0]] += 1
        (u_i, d_i), (u_r, d_r) = _pixel(camera, [*item, 0.0]), _pixel(camera, [*ref, 0.0])
        expect = {"left_of": u_i < u_r, "right_of": u_i > u_r, "in_front_of": d_i < d_r, "behind": d_i > d_r}
        assert expect[held[0]], (held[0], item, ref)
    assert min(n.values()) > 50  # each band was tried


# --- every declared task ----------------------------------------------------------------------------

SAYS = {"pick_place": r"(Put|Place) the [a-z ]+ (in|on|next to|to the left of|to the right of|in front of|behind) "
                      r"the [a-z ]+",
        "stack": r"Stack the [a-z ]+ on the [a-z ]+", "pick_up": r"Pick up the [a-z ]+",
        "push_to": r"Push the [a-z ]+ (onto|next to|to the left of|to the right of|in front of|behind) the [a-z ]+",
        "press": r"Press the (red|green|blue|left|middle|right) button",
        "open": r"(Open|Pull out) the ((top|middle|bottom|left|right) drawer|door) of the [a-z ]+",
        "close": r"(Close|Shut) the ((top|middle|bottom|left|right) drawer|door) of the [a-z ]+",
        "turn": r"(Turn|Push) the lever of the [a-z ]+ (over )?to the (left|right)",
        "slide": r"(Slide the lid of the [a-z ]+ (open|shut)|Close the sliding lid of the [a-z ]+)",
        "sequence": r"(Put|Push|Open|Press|Close|Turn|Slide) the [a-z ]+((, then |, | and )"
                    r"(put|push|open|press|close|turn|slide|pick up) the [a-z ]+){1,2}",
        "wipe": r"Wipe (the (coffee|tea|orange juice|grape juice) spill (to the left of|to the right of) the [a-z ]+|up the "
                r"(orange juice|grape juice)) with the [a-z ]+",
        "insert": r"(Insert|Put) the [a-z]+ (round|square) peg (into|in) the (round|square) hole of the [a-z ]+"}
"""What each family's instructions read as."""


def test_there_are_declared_tasks_of_every_relation_and_their_instructions_are_unique():
    names = declared_names()
    family = {n: make_task(n).family for n in names}
    named = [n for n in names if n != "pick_place_random" and family[n] == "pick_place"]
    assert "pick_place_random" in names and len(named) >= 8
    assert sum(f == "pick_up" for f in family.values()) >= 3 and sum(f == "stack" for f in family.values()) >= 2
    assert sum(f == "push_to" for f in family.values()) >= 2 and sum(f == "press" for f in family.values()) >= 2
    assert sum(f == "open" for f in family.values()) >= 2 and sum(f == "close" for f in family.values()) >= 2
    assert sum(f == "turn" for f in family.values()) >= 2 and sum(f == "slide" for f in family.values()) >= 2
    assert sum(f == "wipe" for f in family.values()) >= 2 and sum(f == "insert" for f in family.values()) >= 2
    relations = {r for n in named for r in make_task(n).config.relations}
    assert relations == set(rel.RELATIONS)
    said: dict[str, str] = {}
    for name in names:
        for seed in range(5000, 5003):
            ep = make_task(name).build(seed)
            assert said.setdefault(ep.instruction, name) == name, (ep.instruction, name, said[ep.instruction])
            assert re.fullmatch(SAYS[family[name]], ep.instruction), ep.instruction


def _stay(req):
    gt = req.ground_truth
    return default_answer(gt.box, [gt.trace[0]] * 3)


@pytest.mark.parametrize("scene", [pytest.param(n, id=n) for n in scene_names() if n in declared_names()
                                   and task_class(n, check=False).family != "sequence"])  # tests/test_sequence.py
def test_every_declared_task_the_expert_solves_in_order_and_a_stay_answer_fails(scene):
    task = make_task(scene)
    ep = task.build(5001)
    assert not task.evaluate(ep).success  # the item does not start in the relation
    r = run_episode(load_config([f"scene={scene}", "seed=5001", "policy=expert", *SMALL]), pictures=False).result
    assert r.success and list(r.subgoals) == [g.name for g in task.subgoals] and all(r.subgoals.values()), r.outcome
    roles = ({"item": "task_object"} if task.family == "pick_up" else
             {ep.state.parts[ep.state.target]: "task_object", "panel": "furniture"} if task.family == "press" else
             {"handle": "task_object", "cabinet": "furniture"} if task.family in ("open", "close") else
             {"knob": "task_object", "tap": "furniture"} if task.family == "turn" else
             {"knob": "task_object", "lid": "task_object", "box": "furniture"} if task.family == "slide" else
             {"tool": "task_object", "spill": "reference", "decoy_spill": "distractor"} if task.family == "wipe" else
             {"peg": "task_object", "receptacle": "reference"} if task.family == "insert" else
             {"item": "task_object", "reference": "reference"})
    assert {o.name: o.role for o in r.objects}.items() >= roles.items()
    stay = run_episode(load_config([f"scene={scene}", "seed=5001", *SMALL]), policy=FixedAnswer(_stay),
                       pictures=False).result
    flags = list(stay.subgoals.values())
    goal = {"pick_up": "held", "push_to": "at_target", "press": "pressed", "open": "opened",
            "close": "closed", "turn": "turned", "slide": "slid", "wipe": "wiped",
            "insert": "inserted"}.get(task.family, "placed")  # a stay
    # answer may lift a pick_up item a little
    assert not stay.success and not stay.subgoals[goal] and flags == sorted(flags, reverse=True)


# --- the data path ----------------------------------------------------------------------------------

def _docs_example() -> tuple[str, str]:
    """The "Add a task" example of docs/tasks.md: (its folder name, its task.yaml)."""
    text = DOCS.read_text()
    found = re.search(r"`scenes/(\w+)/task\.yaml`:\s*\n+```yaml\n(.*?)```", text, re.S)
    assert found, "docs/tasks.md: no `scenes/<name>/task.yaml` example followed by a ```yaml block"
    return found.group(1), found.group(2)


@pytest.fixture
def extra_dir(tmp_path):
    """A folder for extra scenes; the registry as it was afterwards (add_scene_dir sets os.environ
    itself, so monkeypatch, which would restore what it set, is not used)."""
    before = os.environ.pop(registry.SCENES_ENV, None)
    registry._task_classes.cache_clear()
    yield tmp_path
    os.environ.pop(registry.SCENES_ENV, None)
    if before is not None:
        os.environ[registry.SCENES_ENV] = before
    registry._task_classes.cache_clear()


def test_the_docs_example_task_added_from_a_folder_outside_the_repo_runs(extra_dir):
    name, text = _docs_example()
    assert name not in scene_names()
    (extra_dir / name).mkdir()
    (extra_dir / name / "task.yaml").write_text(text)
    registry.add_scene_dir(extra_dir)
    assert name in scene_names() and name in declared_names()
    r = run_episode(load_config([f"scene={name}", "seed=5002", "policy=expert", *SMALL]), pictures=False).result
    assert r.success, r.outcome


def test_a_bad_declared_task_is_listed_and_fails_naming_its_file_when_used(extra_dir):
    """The registry reads a task file's form at once and its config's checks when the task is used."""
    (extra_dir / "my_bad_task").mkdir()
    path = extra_dir / "my_bad_task" / "task.yaml"
    path.write_text("family: pick_place\nrelations: [in]\nreferences: [mug_red]\n")
    registry.add_scene_dir(extra_dir)
    assert "my_bad_task" in scene_names()
    assert load_config(["scene=wipe_table"]).scene == "wipe_table"  # every other scene still loads
    with pytest.raises(ValueError, match="no reference of") as e:
        registry.task_class("my_bad_task")
    assert str(path) in str(e.value)
    with pytest.raises(ConfigError, match=re.escape(str(path))):
        load_config(["scene=my_bad_task"])


def test_the_extra_folder_is_gone_after_the_test_that_added_it():
    """Runs after the one above (file order): the registry holds the repository's tasks only."""
    assert _docs_example()[0] not in scene_names() and os.environ.get(registry.SCENES_ENV) == ENV_AT_START


@pytest.mark.parametrize("text, says", [
    ("family: stacking\n", "family 'stacking' not one of"),
    ("family: stack\nrelations: [in]\n", "relations must be ['on']"),
    ("family: stack\nreferences: [mug_red]\n", "no reference of"),
    ("family: pick_up\nlift_height_m: 0.5\n", "lift_height_m must be in"),
    ("family: pick_up\nitems: [bowl_blue]\n", "has no library grasp"),
    ("family: pick_up\ninstruction: \"Pick up the {reference}\"\n", "may use only {item}"),
    ("family: pick_place\nrelation: [on]\n", "not fields of PickPlaceConfig"),
    ("family: pick_place\nrelations: [under]\n", "relations must name some of"),
    ("family: pick_place\nrelations: [in]\nreferences: [plate_white, mug_red]\nitems: [block_red]\n", None),
    ("family: pick_place\nrelations: [in]\nreferences: [mug_red]\n", "no reference of"),
    ("family: pick_place\nrelations: [on]\nreferences: [coaster_felt]\nitems: [mug_red]\n", "none of"),
    ("family: pick_place\nitems: [bowl_blue]\n", "has no library grasp"),
    ("family: push_to\nitems: [apple]\n", "does not slide"),
    ("family: push_to\nrelations: [on]\nreferences: [bowl_white]\n", "no reference of"),
    ("family: push_to\nrelations: [in]\n", "relations must name some of"),
    ("family: push_to\napproach_deg: [40, 120]\n", "approach_deg must lie in"),
    ("family: press\nnaming: size\n", "naming must be one of"),
    ("family: press\ntargets: [button_pink]\n", "not buttons of 'button_panel'"),
    ("family: press\npanel: block_red\n", "is not a button panel"),
    ("family: press\nthreshold_m: 0.03\n", "threshold_m must be in"),
    ("family: turn\nside: up\n", "side must be one of ('left', 'right')"),
    ("family: turn\nturn_deg: 80\n", "need 0 < turn_deg <= expert_turn_deg < 100.0"),
    ("family: turn\ntap: button_panel\n", "has no single part on a vertical hinge"),
    ("family: turn\ninstruction: \"Turn the {knob}\"\n", "may use only {part}, {object} and {side}"),
    ("family: turn\ninstruction: \"Turn the {object}\"\n", "must name the side with {side}"),
    ("family: slide\nto: ajar\n", "to must be one of ('open', 'shut')"),
    ("family: slide\nclosed_m: 0.2\n", "closed_m must be in (0, 0.12)"),
    ("family: slide\nbox: mixer_tap\n", "has no single part on a horizontal slide"),
    ("family: slide\nopen_fraction: 0.95\n", "need 0 < open_fraction <= expert_fraction <= 1"),
])
def test_a_declared_task_is_checked_when_it_is_loaded(tmp_path, text, says):
    (tmp_path / "my_task").mkdir()
    path = tmp_path / "my_task" / "task.yaml"
    path.write_text(text)
    if says is None:
        cls = declare(path)
        assert cls.name == "my_task" and cls().config.relations == ("in",)  # YAML's `on` / `in` stay words
        return
    with pytest.raises(ValueError, match=re.escape(says)) as e:
        declare(path)
    assert str(path) in str(e.value)


def test_a_declared_task_takes_scene_overrides_like_a_hand_written_one():
    from sim2d3d.config.scene import task_config
    from sim2d3d.config.sections import ConfigError

    with pytest.raises(ConfigError, match="quote it"):  # the command line's YAML reads a bare `on` as True
        task_config(load_config(["scene=pick_place_random", "scene.relations=[on]"]))
    config = task_config(load_config(["scene=pick_place_random", "scene.relations=['on']", "seed=5003"]))
    assert config.relations == ("on",) and config.items == make_task("pick_place_random").config.items
    ep = make_task("pick_place_random", config).build(5003)
    assert ep.state.relation == "on" and " on the " in ep.instruction


def test_the_item_starts_clear_of_the_reference_by_the_start_gap():
    """MuJoCo's distance between the item's and the reference's colliders at the start is at least
    `start_gap_m` (the layout's discs bound the shapes, so the true gap is no smaller)."""
    for name in ("put_block_right_of_plate", "put_apple_on_plate", "put_sponge_next_to_bowl"):
        task = make_task(name)
        for seed in range(5000, 5004):
            ep = task.build(seed)
            m, d = ep.model, ep.data
            geoms = {b: [g for g in range(m.ngeom) if m.geom_bodyid[g] == m.body(b).id and m.geom_contype[g]]
                     for b in ("item", "reference")}
            gap = min(mujoco.mj_geomDistance(m, d, a, b, 1.0, None) for a in geoms["item"] for b in geoms["reference"])
            assert gap >= task.config.start_gap_m - 1e-3, (name, seed, gap)


def test_replan_state_reads_the_item_and_the_reference_where_they_are_now():
    task = make_task("put_mug_left_of_bowl")
    ep = task.build(5004)
    m, d = ep.model, ep.data
    for body, shift in (("item", [0.03, -0.02]), ("reference", [-0.02, 0.04])):
        adr = m.jnt_qposadr[m.body(body).jntadr[0]]  # its free joint: x, y, z, quaternion
        d.qpos[adr:adr + 2] += shift
    mujoco.mj_forward(m, d)
    s = task.replan_state(ep)
    assert np.allclose(s.item_xy, ep.state.item_xy + [0.03, -0.02], atol=1e-9)
    assert np.allclose(s.reference_xy, ep.state.reference_xy + [-0.02, 0.04], atol=1e-9)
    assert np.allclose(s.goal_xy, ep.state.goal_xy + [-0.02, 0.04], atol=1e-9)  # the goal moves with the reference
    plan = task.expert_now(ep, replan=True).trace_world
    assert np.allclose(plan[0, :2], task.expert(ep).trace_world[0, :2] + [0.03, -0.02], atol=1e-9)


def test_suites_are_rules_over_the_registry():
    from sim2d3d.config.sections import ConfigError
    from sim2d3d.config.selection import parse_scenes
    from sim2d3d.families.suites import SUITES
    from sim2d3d.sweep.config import make_plan

    got = {name: parse_scenes(f"suite:{name}") for name in SUITES}
    assert set(got["scenes"]) | set(got["families"]) == set(scene_names())
    assert not set(got["scenes"]) & set(got["families"]) and set(got["families"]) == set(declared_names())
    families = ("pick_place", "pick_up", "stack", "push_to", "press", "open", "close", "turn", "slide", "sequence",
                "wipe", "insert")
    by_family = [got[f] for f in families]
    assert sorted(n for names in by_family for n in names) == got["families"]  # each declared task in one family
    assert all(make_task(n).family == f for f in families for n in got[f])
    assert set(got["press"]) < set(got["articulated"]) and "press_button" in got["articulated"]
    assert set(got["open_close"]) == set(got["open"]) | set(got["close"]) and set(got["open_close"]) < set(
        got["articulated"]) and {"open_drawer", "open_door"} < set(got["articulated"]) - set(got["open_close"])
    assert set(got["turn"]) | set(got["slide"]) < set(got["articulated"]) and min(len(got["turn"]), len(got["slide"])) >= 2
    assert all(make_task(n).skill in ("press", "pull", "close", "turn", "slide") for n in got["articulated"]) and not set(got["push_to"]) & set(
        got["articulated"])
    assert not set(got["spatial"]) & set(got["containers"])
    assert {"push_block_next_to_bowl", "push_box_left_of_plate"} <= set(got["spatial"])  # a push says a relation too
    for name in got["spatial"]:
        assert make_task(name).family in ("pick_place", "push_to")
        assert set(make_task(name).config.relations) <= {"next_to", *rel.SIDE_RELATIONS}
    for name in got["containers"]:
        assert set(make_task(name).config.relations) <= {"in", "on"}
    assert len(got["spatial"]) >= 4 and len(got["containers"]) >= 3
    plan = make_plan(["scenes=suite:spatial", "seeds=0:2"])
    assert sorted({s.scene for s in plan.specs}) == got["spatial"]
    with pytest.raises(ConfigError, match="suite 'nope' not one of scenes, pick_place"):
        parse_scenes("suite:nope")


# --- the pick_up and stack families ------------------------------------------------------------------

def test_the_hold_height_is_where_the_last_ray_passes_nearest_the_vertical_through_the_grasp():
    from sim2d3d.lift.depth import LiftResult
    from sim2d3d.skills.pick_up import hold_lift_m

    rng = np.random.default_rng(0)
    origin = np.array([1.45, 0.0, 1.25])
    for _ in range(20):
        grasp = np.array([rng.uniform(0.35, 0.6), rng.uniform(-0.2, 0.2), rng.uniform(0.76, 0.8)])
        aim = grasp + [*rng.normal(0, 0.02, 2), rng.uniform(-0.02, 0.25)]  # a pixel off the vertical
        dirs = np.array([grasp - origin, aim - origin])
        dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
        lift = LiftResult(None, np.zeros((0, 3)), 0.75, np.zeros((2, 2)), np.zeros((2, 3)), origin, dirs, ())
        s = np.linspace(0.0, 3.0, 300001)[:, None]  # brute force: the ray's point nearest the vertical
        pts = origin + s * dirs[1]
        best = pts[np.argmin(np.hypot(*(pts[:, :2] - grasp[:2]).T))]
        assert hold_lift_m(lift, grasp) == pytest.approx(best[2] - grasp[2], abs=2e-4)


def _free_pose(ep, body: str, pos=None, quat=None):
    m, d = ep.model, ep.data
    adr = m.jnt_qposadr[m.body(body).jntadr[0]]
    if pos is not None:
        d.qpos[adr:adr + 3] = pos
    if quat is not None:
        d.qpos[adr + 3:adr + 7] = quat
    mujoco.mj_forward(m, d)


def test_pick_up_needs_the_item_held_up_not_just_up():
    task = make_task("pick_up_block")
    ep = task.build(5005)
    mujoco.mj_step(ep.model, ep.data, 50)  # settled: contacts with the table
    assert not task.evaluate(ep).success and task.evaluate(ep).details["on_table"]
    up = [*ep.state.item_xy, ep.data.xpos[ep.model.body("item").id][2] + task.config.lift_height_m + 0.01]
    _free_pose(ep, "item", pos=up)  # above the height, in no hand
    out = task.evaluate(ep)
    assert out.details["bottom_m"] >= task.config.lift_height_m and not out.details["held"] and not out.success
    assert [g.name for g in task.subgoals] == ["reached", "grasped", "lifted", "held"]


def test_stack_needs_the_base_standing():
    task = make_task("stack_red_block_on_blue_block")
    ep = task.build(5006)
    mujoco.mj_step(ep.model, ep.data, 50)  # settled: contacts with the table
    assert task._base_standing(ep)[0]
    tip = np.radians(task.config.base_upright_deg + 5) / 2
    z = ep.data.xpos[ep.model.body("reference").id][2] + 0.02
    _free_pose(ep, "reference", pos=[*ep.state.reference_xy, z], quat=[np.cos(tip), np.sin(tip), 0, 0])
    standing, tilt = task._base_standing(ep)
    assert not standing and tilt == pytest.approx(task.config.base_upright_deg + 5, abs=1e-6)


def test_no_clutter_is_called_what_the_item_or_the_reference_is():
    """With every clutter object drawn (n_distractors = the list's length), none reads as the item, nor
    (pick_place) as the reference: "the apple" stays one apple."""
    import dataclasses

    from sim2d3d.families.items import words

    for name, seed in (("pick_up_apple", 5000), ("pick_up_apple", 5001), ("pick_up_block", 5000),
                       ("stack_block_on_tea_box", 5000), ("put_apple_on_plate", 5000),
                       ("put_orange_in_front_of_mug", 5001), ("pick_place_random", 5002)):
        task = make_task(name)
        c = task.config
        task = make_task(name, dataclasses.replace(c, n_distractors=min(len(c.distractor_objects), 6)))
        s = task.build(seed).state
        said = {words(s.item, s.item_colour)}
        if hasattr(s, "reference") and task.family == "pick_place":
            said.add(words(s.reference, s.reference_colour))
        assert s.distractors and all(words(d.shape) not in said for d in s.distractors), (name, seed)


def test_the_pick_up_skill_holds_where_the_trace_ends_and_a_stay_trace_does_not_lift():
    from skill_lifts import ROBOT, synthetic_lift
    from sim2d3d.skills import get_skill

    skill = get_skill("pick_up")
    grasp_z = 0.02  # a 4 cm cube's middle (grasp_height_frac 0.5)
    for up in (0.0, 0.08, 0.15):
        lift = synthetic_lift((0.5, 0.05), 0.04, (0.02, 0.02), [[0.5, 0.05, grasp_z], [0.5, 0.05, grasp_z + up]])
        sp = skill.plan(lift, {}, ROBOT)
        assert sp.failure == "none" and len(sp.plan) == 4
        hold = sp.plan[-1].position
        assert hold == pytest.approx([0.5, 0.05, grasp_z + up], abs=0.004) and sp.plan[-1].gripper == 0.0


# --- the push_to and press families ------------------------------------------------------------------

def test_push_to_layouts_head_for_the_reference_from_outside_the_relation():
    """Every drawn push: the item starts clear of the reference and not in the relation, the goal spot is
    in it, and the push nears the reference all the way (its distance to the reference's axis falls
    monotonically, checked along the line); left_of's goal is left of the reference in the picture."""
    for name in ("push_block_next_to_bowl", "push_box_left_of_plate", "push_block_onto_mat"):
        task = make_task(name)
        for seed in range(5000, 5004):
            s = task.build(seed).state
            start = rel.foot_at(s.foot_centre, s.item_xy, s.item_yaw)
            bands = task.config.bands
            assert not rel.holds(s, start, s.item_yaw, s.reference_xy, s.reference_yaw, bands)
            assert rel.holds(s, s.goal_xy, s.item_yaw, s.reference_xy, s.reference_yaw, bands), (name, seed)
            d = np.array([np.cos(s.push_angle), np.sin(s.push_angle)])
            assert np.allclose((s.goal_xy - start) / np.linalg.norm(s.goal_xy - start), d, atol=1e-9)
            line = start + np.linspace(0, 1, 50)[:, None] * (s.goal_xy - start)
            dist = np.hypot(*(line - s.reference_xy).T)
            if s.relation != "on":
                assert np.all(np.diff(dist) <= 1e-12), (name, seed)
                gap = rel.edge_gap(start, s.item_yaw, s.foot_half, s.reference_xy, s.reference_radius)
                assert gap >= task.config.start_gap_m
            if s.relation == "left_of":
                assert _pixel(task.view_name, [*s.goal_xy, 0])[0] < _pixel(task.view_name, [*s.reference_xy, 0])[0]


def test_push_to_needs_the_item_there_upright_and_never_lifted():
    task = make_task("push_block_next_to_bowl")
    ep = task.build(5007)
    s = ep.state
    mujoco.mj_step(ep.model, ep.data, 20)
    body = s.goal_xy - rel.rot(s.item_yaw) @ s.foot_centre
    _free_pose(ep, "item", pos=[*body, ep.data.xpos[ep.model.body("item").id][2]],
               quat=[np.cos(s.item_yaw / 2), 0, 0, np.sin(s.item_yaw / 2)])
    task.on_control_step(ep)
    assert task.evaluate(ep).success  # slid there on the table
    _free_pose(ep, "item", pos=[*body, ep.data.xpos[ep.model.body("item").id][2] + task.config.lift_tol_m + 0.01])
    task.on_control_step(ep)  # carried over the table a moment
    _free_pose(ep, "item", pos=[*body, ep.data.xpos[ep.model.body("item").id][2] - task.config.lift_tol_m - 0.01])
    out = task.evaluate(ep)
    assert out.details["relation_holds"] and not out.details["never_lifted"] and not out.success
    tip = np.radians(task.config.upright_deg + 5) / 2
    ep = task.build(5007)
    _free_pose(ep, "item", pos=[*body, 0.8], quat=[np.cos(tip), np.sin(tip), 0, 0])
    assert not task.evaluate(ep).success and task.evaluate(ep).details["tilt_deg"] > task.config.upright_deg


def test_press_names_buttons_as_the_picture_shows_them_and_fails_on_a_decoy():
    """The button called left / middle / right is so in the image (pinhole projection); pressing the
    named one alone succeeds, a decoy as well fails."""
    task = make_task("press_button_by_place")
    seen = set()
    for seed in range(5000, 5006):
        ep = task.build(seed)
        s = ep.state
        u = [_pixel(task.view_name, ep.data.xpos[b])[0] for b in s.body_ids]
        assert [s.places[k] for k in np.argsort(u)] == ["left", "middle", "right"]
        assert ep.instruction == f"Press the {s.places[s.target]} button"
        seen.add(s.places[s.target])
        thr = task.config.threshold_m
        s.deepest.travel_m[:] = 0.0
        s.deepest.travel_m[s.target] = thr
        assert task.evaluate(ep).success
        s.deepest.travel_m[(s.target + 1) % 3] = thr
        out = task.evaluate(ep)
        assert not out.success and out.details["decoy_pressed"]
    assert len(seen) >= 2
    colour = make_task("press_button_by_colour").build(5000)
    assert colour.instruction == f"Press the {colour.state.colours[colour.state.target]} button"
    assert colour.state.colours == ("red", "green", "blue")  # the library panel's caps, nearest palette colours


def test_appearance_recolours_the_named_cap_alone_and_the_instruction_names_it():
    """perturb.appearance on a press task: the named cap's material, none other, takes the recorded new
    colour, and the instruction names it ("the left teal button"); the plan's material is the built one."""
    from sim2d3d.perturb.appearance_scenes import plan_for
    from sim2d3d.pipeline.observe import build_for, make_task_for

    cfg = load_config(["scene=press_button_by_place", "seed=5008"])
    task = make_task_for(cfg)
    ep0 = build_for(task, cfg)
    (target,) = plan_for(task, ep0).targets
    cap = ep0.model.material(target.paints[0].material).id
    assert np.allclose(ep0.model.mat_rgba[cap], target.paints[0].built.rgba)
    ep = build_for(task, load_config(["scene=press_button_by_place", "seed=5008", "perturb.appearance=3"]))
    (o,) = ep.perturbation[0].values["objects"]
    changed = np.flatnonzero(np.any(ep.model.mat_rgba != ep0.model.mat_rgba, axis=1))
    assert list(changed) == [cap] and np.allclose(ep.model.mat_rgba[cap, :3], o["rgb"], atol=1e-4)
    s = ep0.state
    assert ep.instruction == f"Press the {s.places[s.target]} {o['to']} button" and o["to"] not in s.colours


# --- the open / close family -------------------------------------------------------------------------

def test_close_path_pushes_home_round_the_hinge_facing_out_of_the_front():
    """A door's handle from open to closed: the close path is the arc (every point at the radius from
    the hinge), it ends `push_past_m` round past the trace's end, and it faces the door's outward
    normal (the radial turned by the standoff's angle), not the way it moves; a drawer's: a line
    facing against the push."""
    from sim2d3d.skills.close import CloseParams, close_path

    p = CloseParams(handle_standoff_m=0.04)
    hinge, r = np.array([0.5, -0.3]), 0.28
    phi = np.arcsin(0.04 / r)  # the bar's angle ahead of the door's plane, seen from the hinge
    door = np.radians(np.linspace(40.0, 0.0, 6))  # the door's angle, open to closed
    pts = np.column_stack([hinge[0] + r * np.cos(door + phi), hinge[1] + r * np.sin(door + phi), np.full(6, 0.2)])
    path, facing, kind = close_path(pts, p)
    assert kind == "arc" and np.allclose(np.hypot(*(path[:, :2] - hinge).T), r, atol=1e-6)
    assert np.allclose(path[0], pts[0], atol=1e-6)
    past = np.arctan2(*(path[-1, :2] - hinge)[::-1]) - np.arctan2(*(pts[-1, :2] - hinge)[::-1])
    assert past * r == pytest.approx(-p.push_past_m, abs=1e-6)
    ang = np.arctan2(path[:, 1] - hinge[1], path[:, 0] - hinge[0]) - phi  # the door's angle at each point
    normal = np.column_stack([-np.sin(ang), np.cos(ang)])
    assert np.allclose(facing[:, :2], normal, atol=1e-6)
    line = np.array([[0.4, -0.1, 0.2], [0.37, -0.05, 0.2], [0.34, 0.0, 0.2]])
    path, facing, kind = close_path(line, p)
    move = (line[-1] - line[0]) / np.linalg.norm(line[-1] - line[0])
    assert kind == "line" and np.allclose(facing, -move) and np.allclose(path[-1], line[-1] + p.push_past_m * move)


def test_open_close_band_and_the_other_drawers():
    """The drawer called top / bottom is the highest / lowest; a close task's part starts open within
    its band; success is the band, and another drawer moved past `others_max_m` fails it."""
    for name in ("open_top_drawer", "close_drawer"):
        task = make_task(name)
        c = task.config
        for seed in range(5000, 5004):
            ep = task.build(seed)
            s = ep.state
            z = [ep.data.xpos[ep.model.body(f"drawer_{w}").id][2] for w in s.unit.places]
            if s.layout.startswith("stack"):
                assert s.unit.places[int(np.argmax(z))] == "top" and s.unit.places[int(np.argmin(z))] == "bottom"
            q, adr = s.start_q[s.target], s.qpos_adr[s.target]
            if task.family == "close":
                assert c.start_fraction[0] * c.travel_m <= q <= c.start_fraction[1] * c.travel_m
                done = c.closed_m * 0.9
            else:
                assert name == "open_top_drawer" and s.phrase == "top drawer" and q == 0.0
                done = c.open_fraction * c.travel_m * 1.05
            assert not task.evaluate(ep).success
            ep.data.qpos[adr] = done
            mujoco.mj_forward(ep.model, ep.data)
            assert task.evaluate(ep).success
            s.largest.moved[(s.target + 1) % len(s.unit.places)] = c.others_max_m * 1.1
            out = task.evaluate(ep)
            assert not out.success and out.details["others_moved"]


def test_appearance_on_a_close_task_recolours_the_door_alone_and_the_instruction_names_it():
    """perturb.appearance on a close task: the door's material (its colour or texture), none other,
    changes, and the instruction names the new colour ("Shut the navy door of the white cupboard")."""
    from sim2d3d.perturb.appearance_paint import texture_id
    from sim2d3d.pipeline.observe import build_for, make_task_for

    cfg = load_config(["scene=close_door", "seed=5008"])
    task = make_task_for(cfg)
    ep0 = build_for(task, cfg)
    ep = build_for(task, load_config(["scene=close_door", "seed=5008", "perturb.appearance=3"]))
    (o,) = ep.perturbation[0].values["objects"]
    m0, m = ep0.model, ep.model

    def texels(model, k):
        t = texture_id(model, k)
        lo = int(model.tex_adr[t]) if t >= 0 else 0
        return model.tex_data[lo:lo + int(model.tex_height[t] * model.tex_width[t] * model.tex_nchannel[t])] if t >= 0 else None

    changed = {m.material(k).name for k in range(m.nmat)
               if not np.array_equal(m0.mat_rgba[k], m.mat_rgba[k]) or not np.array_equal(texels(m0, k), texels(m, k))}
    assert o["object"] == "door" and changed == {"cabinet/door/material0"}
    assert ep.instruction == f"Shut the {o['to']} door of the {ep0.state.unit.words}" and o["from"] in ep0.state.unit.look.door.word
