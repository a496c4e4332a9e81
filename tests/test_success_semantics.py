"""`success` is the task predicate when execution stops, whatever stopped it; `failure` says why it stopped."""

import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.execute import Waypoint
from sim2d3d.pipeline import EpisodeHooks, prepare, stages
from sim2d3d.pipeline.record import episode_success, score
from sim2d3d.policies import make_policy
from sim2d3d.results import EpisodeId, Failure
from sim2d3d.tasks.base import Outcome
from sim2d3d.timing import StageTimer


def _opened_fraction(prep) -> float:
    """The named drawer's slide joint over its travel, read from MuJoCo directly (not from evaluate)."""
    ep, c = prep.episode, prep.task.config
    j = ep.model.joint(ep.state.joints[ep.state.which]).id
    return float(ep.data.qpos[ep.model.jnt_qposadr[j]]) / c.travel


def _oracle_plan_then_a_far_waypoint(cfg):
    """open_drawer's oracle episode up to its plan, with one waypoint 2 m away appended after the retreat."""
    prep = prepare(cfg)
    policy = make_policy(cfg.policy)
    answers = stages.answer(prep, policy, EpisodeId(cfg.scene, int(cfg.seed)))
    parsed = stages.parse(prep, answers, policy)
    assert stages.check_answer(answers, parsed).ok
    splan, verdict = stages.plan(prep, stages.lift(prep, parsed))
    assert verdict.ok
    last = splan.plan[-1]
    far = Waypoint(np.array([2.0, 0.0, 0.3]), last.quat, last.gripper, last.speed, 0.0)
    return prep, stages.Steps(answers, parsed, verdict, plan=splan._replace(plan=splan.plan + (far,)))


def test_a_drawer_opened_before_an_unreachable_last_waypoint_is_a_success_failed_unreachable():
    cfg = load_config(["scene=open_drawer", "seed=0"])
    prep, steps = _oracle_plan_then_a_far_waypoint(cfg)
    try:
        res, verdict = stages.act(prep, steps.plan, stages.exec_config(cfg, prep.task), EpisodeHooks(), StageTimer())
        steps = steps._replace(execution=res, verdict=verdict, outcome=prep.task.outcome(prep.episode))
        opened = _opened_fraction(prep)
    finally:
        prep.renderer.close()
    assert verdict.failure is Failure.UNREACHABLE and res.failed_waypoint == len(steps.plan.plan) - 1
    assert opened >= prep.task.config.success_fraction  # the drawer was pulled open before the stop
    r = score(prep, steps, StageTimer())
    assert r.success is True and r.failure is Failure.UNREACHABLE and r.progress == 1.0 and r.measure == 1.0
    assert r.failure_detail == f"waypoint {len(steps.plan.plan) - 1}"


@pytest.mark.parametrize("failure", [Failure.INVALID_OUTPUT, Failure.MODEL_ERROR])
def test_nothing_ran_is_never_a_success_even_where_the_predicate_holds(failure):
    done = Outcome(True, 1.0, {})
    assert episode_success(done, failure) is False


@pytest.mark.parametrize("failure", [Failure.NONE, Failure.UNREACHABLE, Failure.IK_FAILURE, Failure.UNSTABLE,
                                     Failure.TIMEOUT])
def test_the_predicate_decides_once_the_plan_ran(failure):
    assert episode_success(Outcome(True, 1.0, {}), failure) is True
    assert episode_success(Outcome(False, 0.7, {}), failure) is False
