"""rounds=K: the round-stepping session, per-round records, re-planned ground truth, history prompts,
replay keyed by round, and recovery of a noisy oracle in later rounds."""

import json

import mujoco
import numpy as np
import pytest

from sim2d3d.config import ConfigError, load_config, to_dict
from sim2d3d.pipeline import EpisodeSession, run_episode
from sim2d3d.policies import PolicyRequest, make_policy
from sim2d3d.report.result import write_episode
from sim2d3d.results import EpisodeResult, Failure
from sim2d3d.tasks.registry import make_task

VOLATILE = ("timings_s",)


def _stable(r: EpisodeResult) -> dict:
    return {k: v for k, v in r.to_dict().items() if k not in VOLATILE}


def _run(*overrides, pictures=False):
    cfg = load_config(list(overrides))
    return run_episode(cfg, config_dict=to_dict(cfg), pictures=pictures)


def test_rounds_validated():
    for bad in ("rounds=0", "rounds=-2", "rounds=1.5", "policy.history=maybe"):
        with pytest.raises(ConfigError):
            load_config([bad])
    assert load_config([]).rounds == 1 and load_config([]).policy.history is False


@pytest.mark.parametrize("scene,seed,noise", [("put_in_bowl", 5, 8.0), ("press_button", 0, 8.0)])
def test_rounds_1_is_the_default_record(scene, seed, noise):
    """rounds=1 gives the record of a run without the key; its one round repeats the top-level fields."""
    a = _run(f"scene={scene}", f"seed={seed}", f"policy.noise_px={noise}").result
    b = _run(f"scene={scene}", f"seed={seed}", f"policy.noise_px={noise}", "rounds=1").result
    assert _stable(a) == _stable(b)
    (r,) = a.rounds
    assert r.index == 1 and r.success == a.success and r.failure == a.failure and r.answers == a.answers
    assert r.metrics == a.metrics and r.ground_truth == a.ground_truth and r.execution == a.execution
    assert r.subgoals == a.subgoals and r.flags == a.flags
    assert a.success_round == (1 if a.success else None)


def test_old_records_read_as_one_round():
    old = {"scene": "wipe_table", "seed": 3, "success": True, "failure": "none", "schema": 1}
    r = EpisodeResult.from_dict(old)
    assert r.rounds == () and r.success_round == 1
    assert EpisodeResult.from_dict({**old, "success": False}).success_round is None
    again = EpisodeResult.from_json(_run("scene=put_in_bowl", "seed=5", "policy.noise_px=8", "rounds=2").result.to_json())
    assert len(again.rounds) >= 1 and all(isinstance(x.failure, Failure) for x in again.rounds)


def test_recovery_with_a_noisy_oracle():
    """The oracle's noise is drawn afresh each round: success@3 >= success@1, and episodes failed in round
    1 are done later (seeds 0-4 of two scenes with a mid success rate at 8 px from `front`; not chosen per
    seed; from the default `near`, ~1.6x finer pixels, 8 px is too little noise to fail)."""
    at1 = at3 = recovered = 0
    for scene in ("press_button", "put_in_bowl"):
        for seed in range(5):
            r = _run(f"scene={scene}", f"seed={seed}", "policy.noise_px=8", "rounds=3", "camera=front").result
            assert [x.index for x in r.rounds] == list(range(1, len(r.rounds) + 1))
            assert len(r.rounds) == (r.success_round or 3)  # stops at success, else plays all 3
            assert r.success == (r.success_round is not None) == r.rounds[-1].success
            at1 += r.success_round == 1
            at3 += r.success_round is not None
            recovered += r.success_round is not None and r.success_round > 1
            if len(r.rounds) > 1:  # each later round has its own answer
                assert r.rounds[1].answers != r.rounds[0].answers
    assert at3 >= at1 and recovered >= 1


def _move_free_body(ep, body: str, dxy):
    jnt = ep.model.body(body).jntadr[0]
    adr = ep.model.jnt_qposadr[jnt]
    ep.data.qpos[adr:adr + 2] += dxy
    mujoco.mj_forward(ep.model, ep.data)
    return ep.data.xpos[ep.model.body(body).id, :2].copy()


@pytest.mark.parametrize("scene,body,field", [("put_in_bowl", "block", "block_xy"), ("insert_round_peg", "peg", "peg_xy"),
                                               ("place_next_to", "object", "object_xy"),
                                               ("push_to_target", "block", "block_xy0"), ("wipe_table", "towel", "towel_xy")])
def test_replan_state_reads_the_moved_object(scene, body, field):
    """A later round's expert starts from where the object is now, not where `build` put it."""
    task = make_task(scene)
    ep = task.build(1)
    first = task.expert_now(ep)
    assert np.array_equal(first.trace_world, task.expert(ep).trace_world)  # round 1: the drawn state
    now = _move_free_body(ep, body, np.array([0.03, -0.02]))
    assert np.allclose(getattr(task.replan_state(ep), field), now, atol=1e-9)
    again = task.expert_now(ep, replan=True).trace_world
    shift = np.abs(again[:, :2] - first.trace_world[:, :2]).max()
    assert shift > 0.01  # the plan moved with the object
    if hasattr(ep.state, "support_z"):  # pick-and-place: the grasp follows what the object stands on
        assert np.isclose(task.replan_state(ep).support_z, 0.0, atol=1e-6)
        jnt = ep.model.body(body).jntadr[0]
        ep.data.qpos[ep.model.jnt_qposadr[jnt] + 2] += 0.03  # as if on a 3 cm board
        mujoco.mj_forward(ep.model, ep.data)
        assert np.isclose(task.replan_state(ep).support_z, 0.03, atol=1e-6)
        raised = task.expert_now(ep, replan=True).trace_world
        assert np.isclose(raised[0, 2] - again[0, 2], 0.03, atol=1e-6)  # the grasp 3 cm higher


def test_pull_experts_start_from_the_current_opening():
    drawer = make_task("open_drawer")
    ep = drawer.build(0)
    j = ep.model.joint(ep.state.joints[ep.state.which])
    path0 = drawer.expert(ep).trace_world
    ep.data.qpos[ep.model.jnt_qposadr[j.id]] = 0.05
    mujoco.mj_forward(ep.model, ep.data)
    path1 = drawer.expert_now(ep, replan=True).trace_world
    assert np.allclose(path1[0] - path0[0], 0.05 * ep.state.cabinet.normal)
    door = make_task("open_door")
    ep = door.build(0)
    arc0 = door.expert(ep).trace_world
    ep.data.qpos[ep.model.jnt_qposadr[ep.model.joint(ep.state.joint).id]] = 0.4
    mujoco.mj_forward(ep.model, ep.data)
    arc1 = door.expert_now(ep, replan=True).trace_world
    hinge = np.asarray(ep.state.hinge_world)[:2]
    radius = np.hypot(*(arc0[0, :2] - hinge))
    assert np.isclose(np.hypot(*(arc1[0, :2] - hinge)), radius)  # still on the handle's circle
    turned = np.arctan2(*(arc1[0, :2] - hinge)[::-1]) - np.arctan2(*(arc0[0, :2] - hinge)[::-1])
    assert np.isclose(turned, 0.4)  # starting 0.4 rad further along the arc


def test_session_driven_with_external_answers(tmp_path):
    """The API a gym env drives: observe -> step(texts) -> ...; a bad answer executes nothing, so the
    next round sees the same scene; a good one recorded like the policy's own."""
    cfg = load_config(["scene=put_in_bowl", "seed=5", "rounds=3"])
    oracle = make_policy(cfg.policy)
    with EpisodeSession(cfg) as s:
        obs = s.observe()
        assert obs.index == 1 and obs.rgb.shape == (480, 640, 3) and len(obs.prompts) == 1
        with pytest.raises(ValueError):
            s.step(["a", "b"])
        p0 = s.progress
        rec = s.step(["no coordinates here"])
        assert rec.failure is Failure.INVALID_OUTPUT and rec.execution is None and not s.done
        assert rec.progress == pytest.approx(s.progress, abs=1e-6) and s.progress == p0
        assert np.array_equal(s.frame(), obs.rgb)
        obs2 = s.observe()
        assert obs2.index == 2 and np.array_equal(obs2.rgb, obs.rgb)  # nothing moved
        texts = oracle.respond([PolicyRequest(p, obs2.ground_truth, s.episode_id, obs2.index) for p in obs2.prompts])
        rec2 = s.step(texts)
        assert rec2.success and s.done
        with pytest.raises(RuntimeError):
            s.step(texts)
        out = s.finish()
        with pytest.raises(RuntimeError):
            s.frame()
    r = out.result
    assert r.success and r.success_round == 2 and [x.index for x in r.rounds] == [1, 2]
    assert r.failure is Failure.NONE and r.answers == ("no coordinates here",)  # top level: round 1's answer
    paths = write_episode(tmp_path, out)
    assert {"prompt", "overlay", "round2_prompt", "round2_overlay"} <= set(paths) and all(p.is_file() for p in paths.values())
    assert json.loads(paths["result"].read_text())["success_round"] == 2


def test_history_prompt_shows_the_previous_answer():
    def second_prompt(history):
        cfg = load_config(["scene=put_in_bowl", "seed=5", "rounds=2", f"policy.history={history}"])
        with EpisodeSession(cfg) as s:
            first = s.observe().prompts[0].text
            s.step(["previous answer 123"])
            return first, s.observe().prompts[0].text

    first, plain = second_prompt("false")
    _, shown = second_prompt("true")
    assert plain == first and "previous answer 123" not in plain
    assert shown.startswith(first) and "previous answer 123" in shown


def test_replay_keys_answers_by_round(tmp_path):
    """Answers written per (episode, round) replay into the same record; a line without a round is round 1."""
    direct = _run("scene=put_in_bowl", "seed=7", "camera=front", "policy.noise_px=16", "rounds=3").result
    assert direct.success_round == 2  # seed 7 misses in round 1 at 16 px from front (the library bowls forgive 8 px)
    lines = [{"scene": "put_in_bowl", "seed": 7, "asks": "both", "round": x.index, "answer": x.answers[0]}
             for x in direct.rounds]
    del lines[0]["round"]  # an older line: round 1
    path = tmp_path / "answers.jsonl"
    path.write_text("".join(json.dumps(x) + "\n" for x in lines))
    replayed = _run("scene=put_in_bowl", "seed=7", "camera=front", "rounds=3", "policy=replay", f"policy.replay_path={path}").result
    keys = ("success", "success_round", "answers", "metrics", "progress", "measure", "failure")
    assert {k: getattr(replayed, k) for k in keys} == {k: getattr(direct, k) for k in keys}
    assert [x.answers for x in replayed.rounds] == [x.answers for x in direct.rounds]
    path.write_text(json.dumps(lines[0]) + "\n")  # no round-2 line: round 2 is a model_error
    short = _run("scene=put_in_bowl", "seed=7", "camera=front", "rounds=3", "policy=replay", f"policy.replay_path={path}").result
    assert [x.failure for x in short.rounds] == [Failure.NONE, Failure.MODEL_ERROR, Failure.MODEL_ERROR]


def test_ik_clips_the_fingers_a_later_round_starts_with():
    """A round's plan starts from the fingers as the last one left them (closed, a hair outside their
    range from contact): the IK copy clips them into range, else the first solve is infeasible."""
    from sim2d3d.execute.executor import ExecConfig, make_ik

    ep = make_task("press_button").build(0)
    ik = make_ik(ep.model, ep.robot, ExecConfig())
    fingers = [ik.model.jnt_qposadr[ik.model.joint(n).id] for n in ep.robot.finger_joints]
    assert sorted(ik._other.qadr.tolist()) == sorted(int(a) for a in fingers)
    scene_adr = [ep.model.jnt_qposadr[ep.model.joint(n).id] for n in ep.robot.finger_joints]
    ep.data.qpos[scene_adr] = -2e-6  # closed on nothing, slightly below the lower limit 0
    ik.reset(ep.data)
    assert np.all(ik.q[fingers] >= ik.model.jnt_range[ik.model.joint(ep.robot.finger_joints[0]).id, 0])
    pos, R = ik.tcp_pose()
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.asarray(R, float).ravel())
    res = ik.solve(pos + np.array([0.0, 0.0, 0.05]), quat, 0.02)
    assert res.error is None and res.n_solves > 0


def test_arm_goes_home_after_a_plan_that_stopped_early():
    """open_door seed 0 at 8 px: round 1 stops unreachable with the arm wound against its limits; before
    round 2 the gripper opens and the arm returns home, so round 2 starts from a posture the IK can leave."""
    cfg = load_config(["scene=open_door", "seed=0", "policy.noise_px=8", "rounds=2"])
    with EpisodeSession(cfg) as s:
        r1 = s.step()
        assert r1.failure is Failure.UNREACHABLE and not s.done
        ep = s.episode
        q = [ep.data.qpos[ep.model.jnt_qposadr[ep.model.joint(n).id]] for n in ep.robot.arm_joints]
        assert np.abs(np.array(q) - ep.robot.home_arm_qpos).max() < 0.05
        s.step()
        r = s.finish(pictures=False).result
    assert "rehomed_before_round2" in r.flags and r.rounds[1].failure is not Failure.IK_FAILURE
