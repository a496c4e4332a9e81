"""Ordered subgoals: declared once per task, latched in order from the sim state, in result.json and summaries."""

import csv
from types import SimpleNamespace

import pytest

from answers import FixedAnswer, default_answer
from sim2d3d.config import load_config
from sim2d3d.pipeline import EpisodeHooks, run_episode
from sim2d3d.results import EpisodeResult
from sim2d3d.sweep.summary import subgoal_rows, write_summaries
from sim2d3d.tasks import subgoals as sg
from sim2d3d.tasks.base import TABLE_TOP_Z
from sim2d3d.tasks.registry import make_task
from scene_sample import SCENES


def _stay(req):
    gt = req.ground_truth
    return default_answer(gt.box, [gt.trace[0]] * 3)


@pytest.mark.parametrize("scene", SCENES)
def test_every_scene_declares_ordered_subgoals_the_expert_reaches_and_a_stay_answer_does_not(scene):
    task = make_task(scene)
    names = [g.name for g in task.subgoals]
    assert len(names) >= 3 and len(set(names)) == len(names)
    rounds = f"rounds={task.min_rounds}"  # a multi-step task: one round per step
    r = run_episode(load_config([f"scene={scene}", "seed=0", "policy=expert", rounds]), pictures=False).result
    assert list(r.subgoals) == names and all(r.subgoals.values()), r.subgoals
    stay = run_episode(load_config([f"scene={scene}", "seed=0", rounds]), policy=FixedAnswer(_stay),
                       pictures=False).result
    flags = list(stay.subgoals.values())
    assert list(stay.subgoals) == names and not flags[-1]
    assert flags == sorted(flags, reverse=True)  # a prefix of True: latched in order


def test_subgoals_latch_in_order_only():
    state = {"a": False, "b": True, "c": True}
    goals = tuple(sg.Subgoal(n, lambda t, ep, n=n: state[n]) for n in "abc")
    ep = SimpleNamespace(subgoals_reached=0)
    assert sg.advance(goals, None, ep) == 0  # b and c hold, but a has not yet
    state["a"] = True
    assert sg.advance(goals, None, ep) == 3
    state.update(a=False, b=False)  # latched: a later state does not undo them
    assert sg.advance(goals, None, ep) == 3
    assert sg.as_flags(goals, 1) == {"a": True, "b": False, "c": False}


def test_a_declaration_with_repeated_names_is_refused_when_the_class_is_made():
    base = type(make_task("put_in_bowl"))
    goals = (sg.Subgoal("x", lambda t, ep: True),) * 2
    with pytest.raises(ValueError, match="distinct"):
        type("Dup", (base,), {"subgoals": goals}, name="dup_scene")


def test_lifted_and_opened_match_the_state_measured_independently():
    # put_in_bowl with an answer that stays at the block: the block's height over the run, read by a hook
    heights = []
    cfg = load_config(["scene=put_in_bowl", "seed=0"])
    task = make_task("put_in_bowl")
    rest = TABLE_TOP_Z + float(task.build(0).state.block_half[2])
    hook = EpisodeHooks([lambda m, d, t: heights.append(float(d.xpos[m.body("block").id][2]))])
    r = run_episode(cfg, policy=FixedAnswer(_stay), hooks=hook, pictures=False).result
    assert r.subgoals["lifted"] == (r.subgoals["grasped"] and max(heights) >= rest + sg.LIFT_M)
    assert r.subgoals["lifted"] and not r.subgoals["transported"]
    # open_drawer's expert: the named drawer's slide joint over the run
    c = make_task("open_drawer").config
    ep = make_task("open_drawer").build(1)
    adr = ep.model.jnt_qposadr[ep.model.joint(ep.state.joints[ep.state.which]).id]
    opening = []
    r = run_episode(load_config(["scene=open_drawer", "seed=1", "policy=expert"]), pictures=False,
                    hooks=EpisodeHooks([lambda m, d, t: opening.append(float(d.qpos[adr]))])).result
    assert r.subgoals["opened"] == (max(opening) >= c.travel * c.success_fraction) is True


def test_old_records_without_subgoals_still_load_and_new_ones_keep_their_order():
    old = EpisodeResult.from_dict({"scene": "wipe_table", "seed": 0, "success": True})
    assert old.subgoals == {}
    rec = EpisodeResult("wipe_table", 0, subgoals={"reached": True, "grasped": True, "on_stain": False})
    back = EpisodeResult.from_json(rec.to_json())
    assert list(back.subgoals.items()) == [("reached", True), ("grasped", True), ("on_stain", False)]
    assert EpisodeResult.from_dict({"scene": "x", "seed": 0, "subgoals": None}).subgoals == {}


def _rec(scene, seed, flags, noise):
    names = ("reached", "grasped", "lifted")
    return EpisodeResult(scene, seed, subgoals=dict(zip(names, flags)), sweep={"policy.noise_px": noise},
                         key=f"{scene}/seed={seed}/noise={noise}")


def test_summary_rates_per_scene_and_swept_value(tmp_path):
    recs = [_rec("put_in_bowl", 0, (1, 1, 1), 0.0), _rec("put_in_bowl", 1, (1, 1, 0), 0.0),
            _rec("put_in_bowl", 2, (1, 0, 0), 0.0), _rec("put_in_bowl", 3, (1, 0, 0), 5.0),
            EpisodeResult("put_in_bowl", 4, sweep={"policy.noise_px": 5.0}, key="crashed")]  # no subgoals: none reached
    rows = subgoal_rows(recs, ["policy.noise_px"])
    assert [(r["policy.noise_px"], r["episodes"]) for r in rows] == [(0.0, 3), (5.0, 2)]
    assert rows[0]["subgoals"] == pytest.approx({"reached": 1.0, "grasped": 2 / 3, "lifted": 1 / 3})
    assert rows[1]["subgoals"] == {"reached": 0.5, "grasped": 0.0, "lifted": 0.0}
    paths = write_summaries(tmp_path, recs, ["policy.noise_px"], plots=False)
    md = paths["summary_md"].read_text()
    assert "Where does it fail?" in md and "reached 100% → grasped 67% → lifted 33%" in md
    table = list(csv.DictReader(open(paths["subgoals"])))
    assert [(t["policy.noise_px"], t["subgoal"], t["reached"]) for t in table][:3] == [
        ("0.0", "reached", "3"), ("0.0", "grasped", "2"), ("0.0", "lifted", "1")]


def test_contact_geoms_are_the_contacts_one_by_one():
    import mujoco

    from sim2d3d.config import load_config
    from sim2d3d.pipeline.observe import make_task_for
    from sim2d3d.tasks.contacts import contact_geoms

    ep = make_task_for(load_config(["scene=put_in_bowl"])).build(1)
    m, d = ep.model, ep.data
    d.ncon = 0
    assert contact_geoms(d) == []
    mujoco.mj_step(m, d, nstep=20)
    want = [(int(d.contact[k].geom1), int(d.contact[k].geom2)) for k in range(d.ncon)]
    assert len(want) > 2 and contact_geoms(d) == want
