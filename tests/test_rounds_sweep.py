"""rounds=K in sweeps and exports: success@k / recovery tables against a hand count, the worker-only
rule for later rounds, and the export -> answer -> export-again loop of a replayed multi-round run."""

import csv
import json
import math

import pytest

from sim2d3d.config import ConfigError, load_config
from sim2d3d.export import load_prompts, main as export_main
from sim2d3d.pipeline import run_episode
from sim2d3d.policies import PolicyRequest, make_policy
from sim2d3d.results import EpisodeId, EpisodeResult, RoundResult
from sim2d3d.sweep import run_sweep
from sim2d3d.sweep.rounds_summary import rounds_rows

BASE = ["progress=false", "plots=false", "sample_images=0", "workers=1"]


def _made_up(scene, success_round, k=3):
    played = success_round or k
    rounds = [RoundResult(i, success=(i == success_round)) for i in range(1, played + 1)]
    return EpisodeResult(scene, 0, success=success_round is not None, rounds=rounds, success_round=success_round,
                         config={"rounds": k})


def test_success_at_k_and_recovery_by_hand():
    # scene a: done in rounds 1, 1, 2, 3, never;  scene b: 2, never
    recs = [_made_up("a", s) for s in (1, 1, 2, 3, None)] + [_made_up("b", s) for s in (2, None)]
    rows = rounds_rows(recs, lambda r: (r.scene,))
    a, b, both = rows
    assert a["group"] == ("a",) and (a["episodes"], a["max_rounds"]) == (5, 3)
    assert [a[f"success@{k}"] for k in (1, 2, 3)] == [2 / 5, 3 / 5, 4 / 5]
    assert (a["failed_planned"], a["recovered"], a["recovery_rate"]) == (3, 2, 2 / 3)
    assert [b[f"success@{k}"] for k in (1, 2, 3)] == [0.0, 0.5, 0.5] and b["recovery_rate"] == 0.5
    assert both["group"] is None and both["success@3"] == 5 / 7 and both["recovered"] == 3
    lo, hi = a["success@1_ci"]  # Wilson 95%, 2 of 5, by the textbook formula
    z, n, p = 1.959963984540054, 5, 0.4
    c, h = (p + z * z / (2 * n)) / (1 + z * z / n), z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    assert math.isclose(lo, c - h) and math.isclose(hi, c + h)


def test_a_multi_step_task_recovers_only_past_its_planned_rounds():
    """A two-step task's episode done in round 2 is on plan, one done in round 3 (a spare) recovered."""
    scene = "drawer_then_place"  # min_rounds 2
    (row,) = rounds_rows([_made_up(scene, s) for s in (2, 2, 3, None)], lambda r: (r.scene,))
    assert (row["planned_rounds"], row["success@1"], row["success@2"], row["success@3"]) == (2, 0.0, 0.5, 0.75)
    assert (row["failed_planned"], row["recovered"], row["recovery_rate"]) == (2, 1, 0.5)


def test_oracle_sweep_over_rounds(tmp_path):
    """rounds=[1,2] swept: each record as the direct run's, and rounds.csv counts them."""
    out = tmp_path / "sweep"
    res = run_sweep(BASE + ["scenes=[put_in_bowl]", "seeds=[4,5]", "rounds=[1,2]", "policy.noise_px=8", f"out={out}"])
    assert res.ran == 4 and res.mode == "worker"
    recs = list(res.records.values())
    for r in recs:
        cfg = load_config([f"scene={r.scene}", f"seed={r.seed}", "policy.noise_px=8", f"rounds={r.sweep['rounds']}"])
        direct = run_episode(cfg, pictures=False).result
        assert (r.success_round, [x.answers for x in r.rounds]) == (direct.success_round, [x.answers for x in direct.rounds])
    rows = {row["rounds"]: row for row in csv.DictReader(open(out / "rounds.csv"))}
    for k in (1, 2):
        mine = [r for r in recs if r.sweep["rounds"] == k]
        assert float(rows[str(k)]["success@1"]) == sum(r.success_round == 1 for r in mine) / len(mine)
    two = [r for r in recs if r.sweep["rounds"] == 2]
    assert float(rows["2"]["success@2"]) == sum(r.success_round is not None for r in two) / 2
    assert "## Rounds" in (out / "summary.md").read_text()


def test_main_inference_serves_round_one_only(tmp_path):
    with pytest.raises(ConfigError, match="inference=main"):
        run_sweep(BASE + ["scenes=[put_in_bowl]", "seeds=[0]", "rounds=2", "inference=main", f"out={tmp_path}"])


def test_export_answer_loop_over_rounds(tmp_path):
    """Export round 1, answer it, export again with those answers: round 2's prompts (those episodes not
    done), answer, replay: the record of a direct run (seed 0 at 16 px from `front`, whose pixels are ~1.6x
    coarser than the default `near`'s: it fails round 1, as the test needs)."""
    oracle = make_policy(load_config(["policy.noise_px=16"]).policy)
    direct = run_episode(load_config(["scene=put_in_bowl", "seed=0", "policy.noise_px=16", "rounds=2", "camera=front"]),
                         pictures=False).result
    answers = tmp_path / "answers.jsonl"
    lines = []
    for r in (1, 2):
        d = tmp_path / f"r{r}"
        args = ["scenes=[put_in_bowl]", "seeds=[0]", "rounds=2", "camera=front", f"out={d}"]
        if lines:
            args += ["policy=replay", f"policy.replay_path={answers}"]
        assert export_main(args) == 0
        items = load_prompts(d / "prompts.jsonl")
        assert [rec["round"] for rec, _ in items] == [r]
        want = [o._asdict() for o in direct.rounds[r - 1].objects]  # that round's own image, as its record says
        assert want and [rec["objects"] for rec, _ in items] == [want]
        gt = direct.rounds[r - 1].ground_truth  # the ground truth of that round, as the direct run saw it
        gt = type("GT", (), {"box": gt.box, "trace": gt.trace, "image_size": (640, 480), "distractor_boxes": ()})
        texts = oracle.respond([PolicyRequest(p, gt, EpisodeId("put_in_bowl", 0), rec["round"]) for rec, p in items])
        lines += [dict(rec, answer=t) for (rec, _), t in zip(items, texts)]
        answers.write_text("".join(json.dumps(x) + "\n" for x in lines))
    replayed = run_episode(load_config(["scene=put_in_bowl", "seed=0", "rounds=2", "camera=front", "policy=replay",
                                        f"policy.replay_path={answers}"]), pictures=False).result
    assert replayed.success_round == direct.success_round == 2
    assert [x.answers for x in replayed.rounds] == [x.answers for x in direct.rounds]


def test_replay_sweep_over_rounds(tmp_path):
    """policy=replay in a sweep with rounds=3: each round's answer looked up by (episode, round)."""
    direct = run_episode(load_config(["scene=put_in_bowl", "seed=5", "policy.noise_px=8", "rounds=3"]),
                         pictures=False).result
    path = tmp_path / "answers.jsonl"
    path.write_text("".join(json.dumps({"scene": "put_in_bowl", "seed": 5, "asks": "both", "round": x.index,
                                        "answer": x.answers[0]}) + "\n" for x in direct.rounds))
    res = run_sweep(BASE + ["scenes=[put_in_bowl]", "seeds=[5]", "rounds=3", "policy=replay",
                            f"policy.replay_path={path}", f"out={tmp_path / 'sw'}"])
    (r,) = res.records.values()
    assert res.mode == "worker" and r.success_round == direct.success_round
    assert [x.answers for x in r.rounds] == [x.answers for x in direct.rounds]
