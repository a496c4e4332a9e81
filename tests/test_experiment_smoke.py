"""The RLVR experiment (python -m sim2d3d.train.experiment) end to end at profile=smoke: every stage
on a handful of rows; SFT must lower the loss and beat the untrained model's val IoU. Then its
resumability: a rerun skips finished stages and remakes what was lost identically, a GRPO arm cut
after its first checkpoint resumes from it and ends where the uninterrupted run ended."""

import csv
import json
import shutil
from pathlib import Path

import pytest

from tiny_qwen import require_hf

require_hf()
pytest.importorskip("trl")
pytest.importorskip("datasets")
# ~220 CPU s in all (about 3-4 min on 2 quiet cores); the fixture's run counts against the first test,
# so the limit leaves room for a machine shared with other jobs
pytestmark = pytest.mark.timeout(1800)

from sim2d3d.train.experiment.arms import ARM_NAMES, loss_curve, reward_curve  # noqa: E402
from sim2d3d.train.experiment.data import Context  # noqa: E402
from sim2d3d.train.experiment.evaluate import POLICIES  # noqa: E402
from sim2d3d.train.experiment.run import run_experiment  # noqa: E402
from sim2d3d.train.experiment.settings import STAGE_NAMES, ExperimentSettings  # noqa: E402
from sim2d3d.train.experiment.stages import done  # noqa: E402


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    out = tmp_path_factory.mktemp("rlvr") / "smoke"
    result = run_experiment(ExperimentSettings(out=str(out), profile="smoke"))
    print({o.name: (round(o.wall_s, 1), round(o.cpu_s, 1)) for o in result.stages})
    return out, result


def _weights(folder):
    from safetensors.torch import load_file

    out = {}
    for f in sorted(Path(folder).glob("*.safetensors")):
        out.update(load_file(str(f)))
    return out


def test_smoke_runs_every_stage_and_sft_learns(smoke):
    out, result = smoke
    assert [o.name for o in result.stages] == list(STAGE_NAMES) and not any(o.skipped for o in result.stages)
    for name in ("sft_all", "sft_half"):  # SFT lowers the loss
        losses = [loss for _, loss in loss_curve(Context(out, None), name)]
        assert len(losses) >= 5 and losses[-1] < 0.25 * losses[0], (name, losses)
    curves = done(out, "curves")["result"]
    first, last = curves["sft_all"][0], curves["sft_all"][-1]
    assert first["step"] == 0 and last["step"] == result.manifest["settings"]["sft_steps"]
    assert last["iou"] > first["iou"], curves["sft_all"]  # the trained model's val IoU beats the untrained one's
    # GRPO arms: every step logged its reward, the simulator's share of the step is measured
    for name in ("grpo_open", "grpo_sim", "grpo_both"):
        log = reward_curve(Context(out, None), name)
        assert [e["step"] for e in log] == [1, 2], log
        has_sim = any("sim_reward" in k for k in log[0])
        assert has_sim == (name != "grpo_open"), log[0]
        steps = [json.loads(line) for line in (out / "arms" / name / "sim_steps.jsonl").read_text().splitlines()]
        assert [t["step"] for t in steps] == [1, 2] and all(0 <= t["sim_share"] <= 1 for t in steps)
        # a sim arm's every step scores its completions with SimReward: run in physics (the wait is
        # measured), refused by the parser (no physics, no wait: a 200-step model's samples may all be) or cached
        assert all((t["sim_completions"] > 0) == has_sim for t in steps), steps
        assert all(t["sim_episodes"] + t["sim_invalid"] <= t["sim_completions"] for t in steps), steps
        assert all((t["sim_wait_s"] > 0) == (t["sim_episodes"] > 0) for t in steps), steps
    # the table: both sets x every policy, the oracle's answers match the ground truth
    with open(out / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [(r["set"], r["policy"]) for r in rows] == [(s, p) for s in ("ID", "OOD") for p in POLICIES]
    oracle = [r for r in rows if r["policy"] == "oracle"]
    assert all(float(r["iou"]) > 0.9 and float(r["answer_failure_rate"]) == 0 for r in oracle), oracle
    assert all(int(float(r["episodes"])) == 4 for r in rows)  # 2 scenes x 2 seeds
    for set_name in ("test", "ood"):
        assert (out / "compare" / set_name / "compare.md").is_file()
    for png in ("sft_loss.png", "grpo_reward.png", "val_curves.png"):
        assert (out / "plots" / png).stat().st_size > 5000
    model = result.manifest["stages"]["model"]["result"]
    assert model["parameters"] == sum(v.numel() for v in _weights(out / "model" / "untrained").values())
    assert model["image_input"]["resized"][0] * model["image_input"]["resized"][1] <= 50176


def test_a_rerun_skips_finished_stages_and_remakes_lost_results_identically(smoke):
    out, _ = smoke  # in place: the sweeps record their model's absolute path, so a moved folder does not resume
    table = (out / "results.csv").read_bytes()
    trained = {p: p.stat().st_mtime_ns for p in (out / "arms").rglob("*.safetensors")}
    # lose one evaluation sweep, the table and the plots, as a run stopped there would
    shutil.rmtree(out / "eval" / "test" / "grpo_sim")
    for name in ("evaluate", "table", "plots"):
        (out / "stages" / f"{name}.json").unlink()
    (out / "results.csv").unlink()
    again = run_experiment(ExperimentSettings(out=str(out), profile="smoke"))
    ran = [o.name for o in again.stages if not o.skipped]
    assert ran == ["evaluate", "table", "plots"], ran
    assert (out / "results.csv").read_bytes() == table  # the re-swept arm scores exactly as before
    assert {p: p.stat().st_mtime_ns for p in (out / "arms").rglob("*.safetensors")} == trained
    with pytest.raises(ValueError, match="sft_steps"):
        run_experiment(ExperimentSettings(out=str(out), profile="smoke", sft_steps=3))


def test_an_interrupted_grpo_arm_resumes_from_its_last_checkpoint(smoke):
    out, _ = smoke
    arm = out / "arms" / "grpo_both"
    assert sorted(p.name for p in arm.glob("checkpoint-*")) == ["checkpoint-1", "checkpoint-2"]
    whole = _weights(arm)
    # what a run killed during step 2 leaves: checkpoint-1, no final model, no marker
    shutil.rmtree(arm / "checkpoint-2")
    for p in arm.iterdir():
        if p.is_file() and p.name != "sim_steps.jsonl":
            p.unlink()
    (out / "stages" / "grpo_both.json").unlink()
    again = run_experiment(ExperimentSettings(out=str(out), profile="smoke", stop_after="grpo_both"))
    ran = {o.name: o for o in again.stages if not o.skipped}
    assert list(ran) == ["grpo_both"] and ran["grpo_both"].result["resumed_from"].endswith("checkpoint-1")
    steps = [json.loads(line)["step"] for line in (arm / "sim_steps.jsonl").read_text().splitlines()]
    assert steps == [1, 2], steps
    resumed = _weights(arm)
    assert resumed.keys() == whole.keys()
    import torch

    assert all(torch.allclose(resumed[k], whole[k], atol=1e-6) for k in whole)
    assert ARM_NAMES[-1] == "grpo_both"


def test_the_grounding_check_reads_the_runs_records(smoke):
    from sim2d3d.train.experiment.grounding import grounding, write

    out, _ = smoke
    found = grounding(out, "test")
    assert [x.arm for x in found] == list(ARM_NAMES) and all(x.episodes == 4 for x in found)
    assert all(0 <= x.prior_iou[0] <= 1 and 0 <= x.iou[0] <= 1 for x in found)
    assert write(out, "ood").read_text().count("\n| ") == 1 + len(ARM_NAMES)
