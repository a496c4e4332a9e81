"""`policy=expert`: the privileged 3D plan executed directly, through `run` and `sweep`; no answer parsed."""

import csv
import json

import numpy as np

from sim2d3d.config import load_config
from sim2d3d.execute import ExecConfig, execute
from sim2d3d.pipeline import run_episode
from sim2d3d.policies import make_policy, policy_traits
from sim2d3d.results import EXPERT_PLAN, EpisodeResult, Failure
from sim2d3d.run import main
from sim2d3d.sweep import run_sweep
from sim2d3d.sweep.store import load_records
from sim2d3d.tasks.registry import make_task


def test_run_cli_executes_the_expert_and_the_record_says_no_answer_was_parsed(tmp_path, capsys):
    out = tmp_path / "ep"
    assert main(["scene=put_in_bowl", "seed=1", "policy=expert", f"out={out}"]) == 0
    assert "privileged 3D plan" in capsys.readouterr().out
    raw = json.loads((out / "result.json").read_text())
    assert raw["flags"][0] == EXPERT_PLAN and raw["metrics"] == {} and raw["answers"] == []
    assert raw["parse"] is None and raw["prediction"] is None and raw["ground_truth"]["trace"]
    r = EpisodeResult.from_dict(raw)
    assert not r.answered and r.executed and r.config["policy"]["name"] == "expert"
    assert r.success and r.failure is Failure.NONE, (r.failure, r.progress)
    assert (out / "overlay.png").stat().st_size > 0


def test_the_expert_episode_is_the_task_expert_plan_run_by_the_controller():
    # independent: build the episode, run Task.expert's plan with the controller, evaluate it
    task = make_task("push_to_target")
    ep = task.build(3)
    res = execute(ep.model, ep.data, task.expert(ep).plan, ep.robot, ExecConfig(max_time=task.horizon_s),
                  on_control_step=lambda m, d, t: task.on_control_step(ep))
    want = task.evaluate(ep)
    r = run_episode(load_config(["scene=push_to_target", "seed=3", "policy=expert"])).result
    assert r.execution.n_physics_steps == res.n_physics_steps and r.success == want.success
    assert r.measure == round(want.measure, 6)
    assert np.isclose(r.tracking_error_max_m, res.tracking_error_max, atol=1e-6)


def test_the_expert_is_scheduled_in_the_worker_and_answers_no_prompt():
    cfg = load_config(["policy=expert"])
    traits = policy_traits(cfg.policy)
    assert traits.needs_ground_truth and traits.runs_in_worker
    answers = make_policy(cfg.policy).respond([None])
    assert answers[0].kind == "no_answer"


def test_sweep_over_oracle_and_expert_keeps_the_expert_out_of_the_metric_columns(tmp_path):
    out = tmp_path / "sw"
    res = run_sweep(["scenes=[wipe_table]", "seeds=0:2", "policy=[oracle,expert]", "workers=1", "progress=false",
                     "plots=false", "sample_images=0", f"out={out}"])
    assert res.ran == 4
    recs = {r.key: r for r in load_records(out / "episodes.jsonl").values()}
    experts = [r for r in recs.values() if r.sweep["policy.name"] == "expert"]
    oracles = [r for r in recs.values() if r.sweep["policy.name"] == "oracle"]
    assert len(experts) == len(oracles) == 2
    assert all(not r.answered and r.metrics == {} and r.success for r in experts)
    assert all(r.answered and r.metrics["iou"] > 0.9 for r in oracles)
    rows = {(row["scene"], row["policy.name"]): row for row in csv.DictReader(open(out / "summary.csv"))}
    assert rows[("wipe_table", "expert")]["iou"] == "" and rows[("wipe_table", "expert")]["success_rate"] == "1.0"
    assert float(rows[("wipe_table", "oracle")]["iou"]) > 0.9
    # the overall row's metrics are the oracle's alone (the expert has none to count as failures)
    assert rows[("ALL", "ALL")]["iou"] == rows[("wipe_table", "oracle")]["iou"]
