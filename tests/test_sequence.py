"""The sequence family (sim2d3d.families.sequence): a task of two or three family steps on one table,
declared as data; its checks, its layout (no step's objects touch another's: MuJoCo's own contacts),
the step each state asks for, success needing every step still done, and one task played by the oracle
round by round."""

from __future__ import annotations

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml

from answers import FixedAnswer, default_answer
from sim2d3d.config import load_config
from sim2d3d.families import family_base
from sim2d3d.families.declared import declare
from sim2d3d.families.sequence import SequenceConfig
from sim2d3d.families.suites import suite_scenes
from sim2d3d.pipeline import run_episode
from sim2d3d.tasks.registry import make_task, task_class
from sim2d3d.tasks.subgoals import body_geoms

DOCS = Path(__file__).resolve().parents[1] / "docs" / "tasks.md"
PUSH = {"family": "push_to", "relations": ["on"], "items": ["block_blue"], "references": ["mat_woven"],
        "reference_y": [0.1, 0.2]}
PRESS = {"family": "press", "instruction": "press the {button}", "panel_y": [-0.2, -0.12]}


@pytest.mark.parametrize("steps, instruction, says", [
    ([PUSH], "{step1}", "a sequence has 2 or 3 steps"),
    ([PUSH, {"family": "wipe"}], "{step1} and {step2}", "`family:` one of"),
    ([{"family": "pick_up"}, PUSH], "{step1} and {step2}", "steps[1]: a pick_up step may only be the last one"),
    ([{**PUSH, "family": "pick_place"}, PUSH], "{step1} and {step2}", "share the bodies ['item', 'reference']"),
    ([PUSH, {**PRESS, "naming": "size"}], "{step1} and {step2}", "steps[2]: naming must be one of"),
    ([PUSH, {**PRESS, "colour": "red"}], "{step1} and {step2}", "steps[2]: "),
    ([PUSH, PRESS], "{step1} and then", "instruction must say every step, ['step2'] missing"),
    ([PUSH, PRESS], "{step1} and {step3}", "instruction may use only {step1}, {step2}"),
])
def test_a_sequence_config_names_what_is_wrong(steps, instruction, says):
    with pytest.raises(ValueError, match=re.escape(says)):
        SequenceConfig(steps=tuple(steps), instruction=instruction)


@pytest.mark.parametrize("spare", [-1, 4, 1.5])
def test_a_bad_spare_rounds_names_the_choices(spare):
    with pytest.raises(ValueError, match=re.escape("spare_rounds must be one of (0, 1, 2, 3)")):
        SequenceConfig(steps=(PUSH, PRESS), spare_rounds=spare)


def test_rounds_auto_gives_every_step_a_round_and_one_to_spare():
    by_steps = {len(task_class(n).config_class.steps): n for n in suite_scenes("sequence")}
    assert set(by_steps) == {2, 3}
    for steps, name in by_steps.items():  # a two-step and the three-step task
        assert load_config([f"scene={name}"]).rounds == steps + 1
        assert load_config([f"scene={name}", "scene.spare_rounds=0"]).rounds == steps
        assert load_config([f"scene={name}", "rounds=7"]).rounds == 7


def test_the_sequence_tasks_and_the_long_horizon_suite():
    names = suite_scenes("sequence")
    assert len(names) >= 4 and set(suite_scenes("long_horizon")) == {*names, "drawer_then_place", "put_both_in_bowl"}
    families = {n: task_class(n).families for n in names}
    assert any(len(f) == 3 for f in families.values())
    assert any({"open", "close"} & set(f) and {"pick_place", "stack"} & set(f) for f in families.values())
    for name, fams in families.items():
        cls = task_class(name)
        assert cls.min_rounds == len(fams) == len(cls.config_class.steps)
        expected = [f"step{k}_{g.name}" for k, f in enumerate(fams, 1) for g in family_base(f).subgoals]
        assert [g.name for g in cls.subgoals] == [g.name for g in make_task(name).subgoals] == expected


def _step_bodies(task, ep) -> list[set[int]]:
    """Each step's colliding geoms: the bodies its family adds and their subtrees (a unit's drawers)."""
    m = ep.model
    out = []
    for step in task.steps:
        roots = {m.body(step.body(b)).id for b in step.role_bodies}
        bodies = {b for b in range(m.nbody) if any(_under(m, b, r) for r in roots)}
        out.append({g for b in bodies for g in body_geoms(ep, b)})
    return out


def _under(m, b: int, root: int) -> bool:
    while b > 0:
        if b == root:
            return True
        b = int(m.body_parentid[b])
    return False


@pytest.mark.parametrize("scene", ["put_block_on_coaster_press_button_and_close_drawer", "push_block_onto_mat_and_press_button"])
def test_no_step_s_objects_touch_another_s_and_no_step_starts_done(scene):
    task = make_task(scene)
    ep = task.build(5002)
    mujoco.mj_forward(ep.model, ep.data)
    geoms = _step_bodies(task, ep)
    contacts = [(int(c.geom1), int(c.geom2)) for c in ep.data.contact[:ep.data.ncon]]
    assert contacts  # the objects stand on the table
    for i in range(len(geoms)):
        for j in range(i + 1, len(geoms)):
            assert not [c for c in contacts if {c[0], c[1]} & geoms[i] and {c[0], c[1]} & geoms[j]]
    assert task.done(ep) == (False,) * len(task.steps) and task.current(ep) == 0
    assert ep.instruction == task.sentence(ep.state.sentences) and ep.instruction[0].isupper()


def _put(ep, body, xy):
    """A free body moved to `xy` [m] on the table, upright, at rest."""
    adr = ep.model.jnt_qposadr[ep.model.body(body).jntadr[0]]
    ep.data.qpos[adr:adr + 2] = xy
    ep.data.qpos[adr + 3:adr + 7] = [1, 0, 0, 0]
    ep.data.qvel[:] = 0
    mujoco.mj_forward(ep.model, ep.data)


def test_the_step_asked_for_follows_the_state_and_undoing_step_one_fails():
    task = make_task("push_block_onto_mat_and_press_button")
    ep = task.build(5004)
    push, press = ep.state.steps
    assert task.skill_for(ep) == "push" and task.affordance_for(ep) == ep.state.affordances[0]
    start = ep.data.xpos[ep.model.body("item").id][:2].copy()
    _put(ep, "item", push.goal_xy - push.foot_centre)  # the brick's footprint centre on the mat
    for _ in range(200):
        mujoco.mj_step(ep.model, ep.data)
    assert task.done(ep) == (True, False) and task.current(ep) == 1
    assert task.skill_for(ep) == "press" and task.affordance_for(ep) == ep.state.affordances[1]
    assert np.array_equal(task.expert(ep).trace_world, task.steps[1].expert(task.view(ep, 1)).trace_world)
    press.deepest.travel_m[press.target] = 0.01  # the named button pressed past the band
    out = task.evaluate(ep)
    assert out.success and out.measure == 1.0 and out.details["steps_done"] == [True, True]
    _put(ep, "item", start)  # step one undone: the brick back where it started
    out = task.evaluate(ep)
    assert not out.success and out.details["steps_done"] == [False, True] and out.measure == 0.5
    assert task.current(ep) == 0 and task.skill_for(ep) == "push"


def _stay(req):
    gt = req.ground_truth
    return default_answer(gt.box, [gt.trace[0]] * 3)


def test_the_oracle_plays_one_step_a_round_and_a_stay_answer_fails():
    scene = "push_block_onto_mat_and_press_button"
    small = [f"scene={scene}", "render.width=320", "render.height=240", "seed=5001"]  # a cap is a few pixels at 160
    task = make_task(scene)
    r = run_episode(load_config([*small, "policy=oracle"]), pictures=False).result
    assert load_config(small).rounds == 3  # two steps and a spare round; done in two, the episode stops
    assert r.success and r.success_round == 2 and [x.skill for x in r.rounds] == ["push", "press"]
    assert list(r.subgoals) == [g.name for g in task.subgoals] and all(r.subgoals.values())
    assert [x.outcome["steps_done"] for x in r.rounds] == [[True, False], [True, True]]  # one step a round
    stay = run_episode(load_config(small), policy=FixedAnswer(_stay), pictures=False).result
    flags = list(stay.subgoals.values())
    assert not stay.success and len(stay.rounds) == 3 and stay.outcome["steps_done"] == [False, False]
    assert not stay.subgoals["step1_at_target"] and flags == sorted(flags, reverse=True)


def test_the_docs_sequence_example_declares_and_builds(tmp_path):
    found = re.search(r"A sequence task,\s+`(\w+)`'s `task\.yaml`:\s*\n+```yaml\n(.*?)```", DOCS.read_text(), re.S)
    assert found, "docs/tasks.md: no sequence example"
    (tmp_path / found.group(1)).mkdir()
    path = tmp_path / found.group(1) / "task.yaml"
    path.write_text(found.group(2))
    cls = declare(path)
    ep = cls().build(5005)
    assert cls.min_rounds == len(cls.config_class.steps) >= 2 and ep.instruction.count(" the ") >= 2


SLIDE = {"family": "slide", "instruction": "slide the {part} of the {object} {to}", "box_y": [-0.2, -0.12]}
PICK_UP = {"family": "pick_up", "instruction": "pick up the {item}", "items": ["block_red"], "item_y": [0.14, 0.22]}
PLACE = {"family": "pick_place", "relations": ["on"], "items": ["mug_red"], "references": ["plate_white"],
         "item_abs_y": [0.2, 0.3], "reference_y": [-0.3, -0.22]}


@pytest.mark.parametrize("steps, bodies", [
    ([SLIDE, PICK_UP], [{}, {}]),
    ([PLACE, PICK_UP], [{}, {"item": "item2"}]),  # pick_up's item renamed: pick_place has one
    ([PLACE, {**PLACE, "items": ["apple"], "references": ["bowl_white"], "relations": ["in"]}],
     [{}, {"item": "item2", "reference": "reference2"}]),
])
def test_new_step_kinds_and_renamed_bodies_lay_out_apart(tmp_path, steps, bodies):
    """A slide, a pick_up (last) and a second pick_place step: their bodies (renamed where an earlier step's
    roles have them), no step's objects touching another's, none done at the start, a knob step's clutter
    only the distractors (another step's item is no clutter)."""
    folder = tmp_path / "my_sequence"
    folder.mkdir()
    (folder / "task.yaml").write_text(yaml.safe_dump({"family": "sequence", "instruction": "{step1} and {step2}",
                                                      "steps": steps}))
    task = declare(folder / "task.yaml")()
    assert [s.body_names for s in task.steps] == bodies
    ep = task.build(5003)
    mujoco.mj_forward(ep.model, ep.data)
    geoms = _step_bodies(task, ep)
    assert all(geoms) and not geoms[0] & geoms[1]
    pairs = [{int(c.geom1), int(c.geom2)} for c in ep.data.contact[:ep.data.ncon]]
    assert not [c for c in pairs if c & geoms[0] and c & geoms[1]]
    assert task.done(ep) == (False, False) and task.current(ep) == 0
    for step, state in zip(task.steps, ep.state.steps):
        if hasattr(state, "clutter"):
            assert len(state.clutter.qpos_adr) == len(ep.state.distractors)
    names = [o.name for o in task.own_objects(ep)]
    assert len(names) == len(set(names)) and {b for r in bodies for b in r.values()} <= set(names)
