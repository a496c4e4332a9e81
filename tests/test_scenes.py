"""Tests parameterised over every registered scene (a new scene is covered automatically)."""

import collections.abc
import dataclasses
import types
import typing

import mujoco
import numpy as np
import pytest

from answers import FixedAnswer, default_answer
from sim2d3d.config import load_config, to_dict
from sim2d3d.execute import ExecConfig, execute
from sim2d3d.pipeline import make_task_for, run_episode
from sim2d3d.tasks.base import TaskConfig, TaskState
from sim2d3d.tasks.registry import make_task, task_class
from scene_sample import HAND_WRITTEN, SCENES, SEEDED

SEEDS = range(10)  # a sample: every scene's expert and oracle rates on 30 held-out seeds are a sweep in docs/tasks.md
NEGATIVE_SEEDS = range(5)  # a do-nothing answer must fail: a few seeds show it (each a full episode)


def _oracle_seeds(scene) -> tuple[range, int]:
    """Seeds and the wins required: 9 of 10; a multi-step scene (each episode several rounds) 5 of 6."""
    return (range(6), 5) if task_class(scene).min_rounds > 1 else (SEEDS, 9)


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
    warnings = {mujoco.mjtWarning(i).name: int(n) for i, n in enumerate(d.warning.number) if n}
    assert warnings == {}


@pytest.mark.parametrize("scene", SCENES)
def test_instruction_names_the_attributes_in_the_scene(scene):
    from sim2d3d.tasks.palette import COLORS

    for seed in range(5):
        ep = make_task(scene).build(seed)
        for value in ep.attributes.values():
            assert str(value) in ep.instruction
        if "color" in ep.attributes:  # the affordance object shows that colour
            shown = _shown_rgb(ep.model, ep.affordance_geom_ids[0])
            if ep.model.geom_matid[ep.affordance_geom_ids[0]] < 0:
                assert np.allclose(shown, COLORS[ep.attributes["color"]])
            else:  # a library object: its tinted material (a texture's mean) is nearest that palette colour
                assert min(COLORS, key=lambda c: np.linalg.norm(shown - COLORS[c])) == ep.attributes["color"]


def _shown_rgb(model, gid: int) -> np.ndarray:
    """The colour a geom is drawn in: its rgba, its material's, or the material's texture's mean times it."""
    mat = model.geom_matid[gid]
    if mat < 0:
        return model.geom_rgba[gid][:3]
    tex = model.mat_texid[mat][mujoco.mjtTextureRole.mjTEXROLE_RGB]
    if tex < 0:
        return model.mat_rgba[mat][:3]
    adr, n, nc = model.tex_adr[tex], model.tex_height[tex] * model.tex_width[tex], model.tex_nchannel[tex]
    return model.tex_data[adr:adr + n * nc].reshape(n, nc)[:, :3].mean(0) / 255 * model.mat_rgba[mat][:3]


def _rounds(scene) -> str:
    """The run key giving `scene` the rounds it needs (one per step of a multi-step task)."""
    return f"rounds={task_class(scene).min_rounds}"


@pytest.mark.parametrize("scene", SEEDED)
def test_expert_succeeds_on_9_of_10_seeds(scene):
    task = make_task(scene)
    wins = {}
    for seed in SEEDS:
        ep = task.build(seed)
        for k in range(task.min_rounds):  # a multi-step task: each step planned from the state the last one left
            res = execute(ep.model, ep.data, task.expert_now(ep, replan=k > 0).plan, ep.robot,
                          ExecConfig(max_time=task.horizon_s), on_control_step=lambda m, d, t: task.on_control_step(ep))
            if res.status != "ok":
                break
        wins[seed] = res.status == "ok" and task.evaluate(ep).success
    assert sum(wins.values()) >= 9, wins


@pytest.mark.parametrize("scene", HAND_WRITTEN)  # a declared task's oracle rate: the sweep in docs/tasks.md
def test_oracle_succeeds_on_9_of_10_seeds_with_valid_ground_truth(scene):
    seeds, needed = _oracle_seeds(scene)
    results = [run_episode(load_config([f"scene={scene}", f"seed={s}", _rounds(scene)]), pictures=False).result
               for s in seeds]
    for r in results:
        for gt in [r.ground_truth] + [rnd.ground_truth for rnd in r.rounds]:  # every round's, from its state
            x0, y0, x1, y1 = gt.box
            assert 0 <= x0 < x1 <= 1000 and 0 <= y0 < y1 <= 1000
            assert (x1 - x0) >= 5 and (y1 - y0) >= 5  # at least ~3 px on each side: visible, not degenerate
            trace = np.asarray(gt.trace)
            assert 3 <= len(trace) <= 10 and np.all((trace >= 0) & (trace < 1000))
    wins = [r.success for r in results]
    assert sum(wins) >= needed, [(r.seed, r.failure, r.progress) for r in results]


@pytest.mark.parametrize("scene", SEEDED)
def test_a_trace_that_stays_at_the_start_fails_on_every_seed(scene):
    def stay(req):
        gt = req.ground_truth
        return default_answer(gt.box, [gt.trace[0]] * 3)

    for seed in NEGATIVE_SEEDS:
        cfg = load_config([f"scene={scene}", f"seed={seed}", _rounds(scene)])
        r = run_episode(cfg, policy=FixedAnswer(stay), pictures=False).result
        assert not r.success, (seed, r.progress)


@pytest.mark.parametrize("scene", SCENES)
def test_camera_jitter_is_one_switch_seeded_and_small(scene):
    plain = make_task(scene).build(0)
    cam = plain.model.cam(plain.camera)
    shaken = [make_task(scene, camera_jitter=True).build(s) for s in (0, 0, 1)]
    pos = [ep.model.cam(ep.camera).pos.copy() for ep in shaken]
    assert np.array_equal(pos[0], pos[1]) and not np.array_equal(pos[0], pos[2])  # seeded
    for p in pos:
        assert 0 < np.abs(p - cam.pos).max() <= 0.02 + 1e-12


def test_camera_jitter_from_the_command_line_keeps_the_oracle_working():
    cfg = load_config(["seed=0", "scene.camera_jitter=true"])
    r = run_episode(cfg, config_dict=to_dict(cfg)).result
    plain = run_episode(load_config(["seed=0"])).result
    assert r.config["task"]["camera_jitter"] is True
    assert r.ground_truth.box != plain.ground_truth.box  # the view moved
    assert r.success, (r.failure, r.progress)


def _matches(value, hint) -> bool:
    """isinstance against a type hint: classes, `X | None`, `tuple[X, ...]`, `tuple[X, Y]`, `Mapping[K, V]`."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        return any(_matches(value, a) for a in args)
    if origin is tuple:
        if not isinstance(value, tuple):
            return False
        if len(args) == 2 and args[1] is Ellipsis:
            return all(_matches(v, args[0]) for v in value)
        return len(value) == len(args) and all(_matches(v, a) for v, a in zip(value, args))
    if origin is collections.abc.Mapping:
        return isinstance(value, collections.abc.Mapping) and all(
            _matches(k, args[0]) and _matches(v, args[1]) for k, v in value.items())
    if hint is type(None):
        return value is None
    return isinstance(value, origin or hint)


@pytest.mark.parametrize("scene", SCENES)
def test_state_is_the_tasks_frozen_typed_state(scene):
    task = make_task(scene)
    assert issubclass(task.state_class, TaskState) and task.state_class is not TaskState
    base = type(task.config).__mro__[1]  # the shared base, one level deep (a declared task: its family's config)
    assert base is TaskConfig or (getattr(task, "declared_in", None) and base.__mro__[1] is TaskConfig), base
    hints = typing.get_type_hints(task.state_class)
    for seed in range(3):
        state = task.build(seed).state
        assert type(state) is task.state_class and type(state).__dataclass_params__.frozen
        for f in dataclasses.fields(state):
            value = getattr(state, f.name)
            assert _matches(value, hints[f.name]), (f.name, hints[f.name], type(value))
            if isinstance(value, np.ndarray):
                assert not value.flags.writeable, f.name
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(state, dataclasses.fields(state)[0].name, None)


@pytest.mark.parametrize("scene", SCENES)
def test_scene_fields_from_the_command_line_reach_the_scene(scene):
    def distractor_bodies(ep):
        return [ep.model.body(i).name for i in range(ep.model.nbody) if ep.model.body(i).name.startswith("distractor")]

    for n in (0, 1):
        task = make_task_for(load_config([f"scene={scene}", f"scene.n_distractors={n}", "scene.horizon_s=7"]))
        assert task.config.n_distractors == n and task.horizon_s == 7.0
        ep = task.build(0)
        assert len(distractor_bodies(ep)) == len(ep.state.distractors) <= n
        assert [d.name for d in ep.state.distractors] == distractor_bodies(ep)
    assert distractor_bodies(make_task_for(load_config([f"scene={scene}", "scene.n_distractors=0"])).build(1)) == []
    plain = make_task_for(load_config([f"scene={scene}"]))
    assert plain.config == type(plain.config)()  # no override: the scene's own defaults
