"""Replay and export: export -> answers file -> replay run scores like a direct run; model_error episodes."""

import json
from types import SimpleNamespace

import numpy as np
import pytest

from sim2d3d.config import load_config, to_dict
from sim2d3d.export import load_prompts, main as export_main
from sim2d3d.pipeline import FAILURES, run_episode
from sim2d3d.policies import ModelError, PolicyRequest, make_policy
from sim2d3d.policies.replay import ReplayMismatchError
from sim2d3d.report.result import write_episode
from sim2d3d.results import EpisodeId
from sim2d3d.run import main as run_main

from answers import FixedAnswer

SCORE_KEYS = ("success", "progress", "failure", "failure_detail", "metrics", "prediction", "answers", "parse")


def _direct(preset, seed, noise=6.0):
    return run_episode(load_config([f"seed={seed}", f"policy.preset={preset}", f"policy.noise_px={noise}"])).result.to_dict()


def _answer_elsewhere(prompts_path, direct_results, noise=6.0):
    """What 'another machine' does: read the exported prompts, answer them, write an answers file.
    The model here is the noisy oracle fed with the ground truth of the direct run."""
    oracle = make_policy(load_config(["policy=oracle", f"policy.noise_px={noise}"]).policy)
    by_ep = {}
    for rec, prompt in load_prompts(prompts_path):
        by_ep.setdefault((rec["scene"], rec["seed"]), []).append((rec, prompt))
    lines = []
    for (scene, seed), items in by_ep.items():
        gt = direct_results[(scene, seed)]["ground_truth"]
        gt = SimpleNamespace(box=np.array(gt["box"]), trace=np.array(gt["trace"]), image_size=(640, 480))
        answers = oracle.respond([PolicyRequest(p, gt, EpisodeId(scene, seed)) for _, p in items])
        lines += [dict(rec, answer=a) for (rec, _), a in zip(items, answers)]
    out = prompts_path.with_name("answers.jsonl")
    out.write_text("".join(json.dumps(x) + "\n" for x in lines))
    return out


@pytest.mark.parametrize("preset,seeds", [("default", [0, 1]), ("maniplvm_r1", [2])])
def test_export_answer_replay_round_trip_scores_like_a_direct_run(tmp_path, preset, seeds, capsys):
    direct = {("wipe_table", s): _direct(preset, s) for s in seeds}
    assert export_main(["scenes=[wipe_table]", f"seeds=[{','.join(map(str, seeds))}]", f"policy.preset={preset}",
                        f"out={tmp_path}"]) == 0
    assert "wrote" in capsys.readouterr().out
    prompts = tmp_path / "prompts.jsonl"
    recs = [json.loads(x) for x in prompts.read_text().splitlines()]
    calls = 1 if preset == "default" else 2
    assert len(recs) == calls * len(seeds) and all(r["answer"] is None for r in recs)
    assert all((tmp_path / r["image"]).is_file() for r in recs)
    answers = _answer_elsewhere(prompts, direct)
    for s in seeds:
        cfg = load_config([f"seed={s}", f"policy.preset={preset}", "policy=replay", f"policy.replay_path={answers}"])
        r = run_episode(cfg, config_dict=to_dict(cfg)).result.to_dict()
        d = direct[("wipe_table", s)]
        assert {k: r[k] for k in SCORE_KEYS} == {k: d[k] for k in SCORE_KEYS}
    assert any(d["execution"] is not None for d in direct.values())  # the round trip covers executed episodes


def _export(tmp_path, seeds="[0]"):
    assert export_main(["scenes=[wipe_table]", f"seeds={seeds}", f"out={tmp_path}"]) == 0
    return tmp_path / "prompts.jsonl"


def test_replay_hash_mismatch_is_a_clear_error(tmp_path, capsys):
    prompts = _export(tmp_path)
    rec = json.loads(prompts.read_text().splitlines()[0])
    rec.update(answer="<answer>{}</answer>", prompt_hash="0" * 64)
    bad = tmp_path / "bad.jsonl"
    bad.write_text(json.dumps(rec) + "\n")
    cfg = load_config(["seed=0", "policy=replay", f"policy.replay_path={bad}"])
    with pytest.raises(ReplayMismatchError, match=r"bad.jsonl:1: the prompt of wipe_table/0 .*re-export"):
        run_episode(cfg)
    assert run_main(["seed=0", "policy=replay", f"policy.replay_path={bad}", f"out={tmp_path / 'o'}"]) == 2
    assert "prompt_hash" in capsys.readouterr().err
    # other render settings make another image: the check catches it too
    rec["prompt_hash"] = json.loads(prompts.read_text().splitlines()[0])["prompt_hash"]
    bad.write_text(json.dumps(rec) + "\n")
    with pytest.raises(ReplayMismatchError, match="image differs"):
        run_episode(load_config(["seed=0", "render.width=320", "render.height=240", "policy=replay",
                                 f"policy.replay_path={bad}"]))
    # ... unless the check is off, and a preset change is named
    r = run_episode(load_config(["seed=0", "render.width=320", "render.height=240", "policy=replay",
                                 f"policy.replay_path={bad}", "policy.replay_check_hash=false"])).result.to_dict()
    assert r["failure"] == "invalid_output"
    with pytest.raises(ReplayMismatchError, match="policy.preset=default"):
        run_episode(load_config(["seed=0", "policy=replay", f"policy.replay_path={bad}", "policy.preset=robobrain1"]))


def test_replay_missing_answer_is_a_model_error_and_the_run_goes_on(tmp_path):
    prompts = _export(tmp_path)  # answers are null
    cfg = load_config(["seed=0", "policy=replay", f"policy.replay_path={prompts}", f"out={tmp_path / 'o'}"])
    out = run_episode(cfg, config_dict=to_dict(cfg))
    r = out.result.to_dict()
    assert r["failure"] == "model_error" and "missing_answer" in r["failure_detail"] and not r["success"]
    assert r["execution"] is None and r["answers"] == [None]
    write_episode(tmp_path / "o", out)  # the record stays JSON
    assert json.loads((tmp_path / "o" / "result.json").read_text())["failure"] == "model_error"
    r = run_episode(load_config(["seed=5", "policy=replay", f"policy.replay_path={prompts}"])).result.to_dict()
    assert r["failure"] == "model_error" and "seed=5" in r["failure_detail"]


def test_model_error_answers_are_classified_not_executed():
    assert "model_error" in FAILURES
    err = ModelError("connection", "ConnectionRefusedError: [Errno 111]", attempts=4)
    r = run_episode(load_config(["seed=0", "policy.preset=maniplvm_r1"]),
                    policy=FixedAnswer(lambda req: err if req.prompt.asks == "trace" else "<answer>[1,2,3,4]</answer>")).result.to_dict()
    assert r["failure"] == "model_error" and r["execution"] is None and not r["success"]
    assert r["failure_detail"] == "connection: ConnectionRefusedError: [Errno 111] (after 4 attempts)"
    assert r["answers"] == ["<answer>[1,2,3,4]</answer>", None]


def test_bad_replay_configs_name_the_fix(tmp_path):
    with pytest.raises(ValueError, match="policy.replay_path"):
        make_policy(load_config(["policy=replay"]).policy)
    (tmp_path / "x.jsonl").write_text("not json\n")
    with pytest.raises(ValueError, match="x.jsonl:1"):
        make_policy(load_config(["policy=replay", f"policy.replay_path={tmp_path / 'x.jsonl'}"]).policy)
    with pytest.raises(ValueError, match="replay"):
        make_policy(load_config(["policy=nope"]).policy)


@pytest.mark.parametrize("extra", [["policy.preset=maniplvm_r1"], ["scene.camera_jitter=true", "render.width=320",
                                                                    "render.height=240"]])
def test_export_prompts_are_the_ones_a_direct_run_asks(extra):
    from sim2d3d.export import ExportConfig, episode_config, episode_prompts

    seen = []
    direct = run_episode(load_config(["seed=3", *extra]), policy=FixedAnswer(lambda req: seen.append(req) or "no"))
    got = episode_prompts(episode_config(load_config(extra, schema=ExportConfig), "wipe_table", 3))
    assert [r.prompt.prompt_hash() for r in got] == [r.prompt.prompt_hash() for r in seen] and len(got) >= 1
    assert all(r.episode == EpisodeId("wipe_table", 3) and r.seed == 3 for r in got)
    assert np.asarray(got[0].ground_truth.box).round(4).tolist() == direct.result.ground_truth.box


def test_answering_an_export_with_the_oracle_is_refused(tmp_path, capsys):
    prompts = _export(tmp_path)
    assert export_main([f"answer={prompts}", "policy=oracle"]) == 2
    assert "ground truth" in capsys.readouterr().err and not (tmp_path / "answers.jsonl").exists()
