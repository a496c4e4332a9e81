"""Training with TRL on a dataset of the scenes, every part real: export (python -m sim2d3d.dataset),
fine-tune a tiny Qwen2.5-VL (SFTTrainer) until its own answers succeed in simulation, served by
`transformers serve` (policy=openai) and loaded locally (policy=hf); then GRPO steps with the
simulation-verified reward (scripts/train_grpo.py)."""

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tiny_qwen import Server, build_tiny_qwen, require_hf

require_hf()
pytest.importorskip("trl")
pytest.importorskip("datasets")

from sim2d3d.config import load_config  # noqa: E402
from sim2d3d.pipeline import run_episode  # noqa: E402
from sim2d3d.policies import make_policy  # noqa: E402
from sim2d3d.train.data import load_rows  # noqa: E402
from sim2d3d.train.sft import SFTSettings, train_sft  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
# short answers (3-4 trace points) that a ~0.5 M-parameter model can learn by heart; one train-split episode each
SCENES = ["press_button", "push_to_target", "open_drawer", "put_in_bowl"]
GEN = ["policy.preset=default", "policy.max_new_tokens=160"]


@pytest.fixture(scope="module")
def dataset_dir(tmp_path_factory):
    from sim2d3d.dataset.__main__ import main

    out = tmp_path_factory.mktemp("dataset")
    assert main([f"scenes=[{','.join(SCENES)}]", "seeds=0:1", "preset=default", f"out={out}", "workers=1",
                 "progress=false"]) == 0
    return out


@pytest.fixture(scope="module")
def sft(dataset_dir, tmp_path_factory):
    root = tmp_path_factory.mktemp("sft")
    base = build_tiny_qwen(root / "base", hidden=128, max_pixels=50176)  # ~0.5 M parameters, 64 image tokens
    t0 = time.perf_counter()
    result = train_sft(SFTSettings(model=str(base), dataset=str(dataset_dir), out=str(root / "sft"), steps=100,
                                   lr=3e-3, batch_size=4, logging_steps=25))
    print(f"sft: 100 steps on 4 rows in {result.train_s:.1f} s (with loading {time.perf_counter() - t0:.1f} s), "
          f"final loss {result.final_loss:.4f}")
    return result


def _episodes(dataset_dir):
    rows = load_rows(dataset_dir)
    return [(r["scene"], r["seed"], r["answer"]) for r in rows]


def _run(policy, items, tmp_path, *cli):
    results = []
    for scene, seed, _ in items:
        cfg = load_config([*cli, f"scene={scene}", f"seed={seed}", f"policy.cache_dir={tmp_path / 'cache'}", *GEN])
        results.append(run_episode(cfg, policy=policy).result.to_dict())
    return results


def _report(tag, items, results):
    for (scene, seed, want), r in zip(items, results):
        print(f"{tag}: {scene}/{seed} success={r['success']} failure={r['failure']} exact={r['answers'][0] == want}")
    return sum(bool(r["success"]) for r in results)


def test_a_fine_tuned_models_own_answers_succeed_served_and_local(dataset_dir, sft, tmp_path):
    items = _episodes(dataset_dir)
    assert sorted(s for s, _, _ in items) == sorted(SCENES) and all(seed >= 1_000_000 for _, seed, _ in items)
    out = Path(sft.out)
    assert {"config.json", "model.safetensors", "tokenizer.json", "train_log.jsonl", "train_summary.json"} <= {p.name for p in out.iterdir()}
    assert sft.final_loss is not None and sft.final_loss < 0.1
    # served: transformers serve on the trained folder, policy=openai
    server = Server(out, tmp_path)
    server.start()
    try:
        cli = ["policy=openai", f"policy.model={out}", f"policy.base_url={server.base_url}", "policy.timeout_s=60"]
        pol = make_policy(load_config([*cli, *GEN]).policy)
        served = _run(pol, items, tmp_path / "openai", *cli)
        pol.close()
    finally:
        server.stop()
    # local: policy=hf on the same folder
    cli = ["policy=hf", f"policy.model={out}", "policy.device=cpu"]
    pol = make_policy(load_config([*cli, *GEN]).policy)
    local = _run(pol, items, tmp_path / "hf", *cli)
    pol.close()
    assert all(r["failure"] != "model_error" for r in served + local), [r["failure_detail"] for r in served + local]
    n_served, n_local = _report("openai", items, served), _report("hf", items, local)
    assert n_served >= 3 and n_local >= 3, (n_served, n_local, [r["answers"] for r in served + local])


def _weights(folder):
    from safetensors.torch import load_file

    out = {}
    for f in sorted(Path(folder).glob("*.safetensors")):
        out.update(load_file(str(f)))
    return out


def test_two_grpo_steps_rewarded_by_the_simulator(dataset_dir, sft, tmp_path):
    from sim2d3d.train.grpo import GRPOSettings, train_grpo

    out = tmp_path / "grpo"
    # sampled hot, so a group's completions differ (some exact, some off, some unreadable)
    s = GRPOSettings(model=sft.out, dataset=str(dataset_dir), out=str(out), steps=2, num_generations=4, batch_size=4,
                     lr=1e-3, max_completion_length=160, temperature=1.0, sim_workers=2)
    result = train_grpo(s)
    log = [json.loads(line) for line in (out / "train_log.jsonl").read_text().splitlines()]
    steps = [e for e in log if "rewards/sim_reward/mean" in e]
    assert len(steps) == 2 and all("rewards/format_reward/mean" in e and "rewards/path_reward/mean" in e for e in steps)
    summary = json.loads((out / "train_summary.json").read_text())
    assert summary["reward_functions"] == ["sim_reward", "format_reward", "path_reward"]
    assert summary["reward_weights"] == [1.0, 0.5, 0.5]
    assert summary["sim_reward"]["episodes_run"] > 0  # physics ran
    # the simulator's rewards differ between different completions
    records = [json.loads(line) for line in (out / "sim_log" / "episodes.jsonl").read_text().splitlines()]
    assert len(records) == 8
    by_answer = {r["answers"][0]: r["run"]["reward"] for r in records}
    assert len(by_answer) >= 2 and len(set(by_answer.values())) >= 2, by_answer
    ran = [r for r in records if r["execution"] is not None]
    assert ran and all(r["run"]["reward"] >= 0 for r in ran)
    # the parameters moved
    before, after = _weights(sft.out), _weights(out)
    assert before.keys() == after.keys()
    assert any(not (before[k] == after[k]).all() for k in before)
    timing = [json.loads(line) for line in (out / "sim_steps.jsonl").read_text().splitlines()]
    assert len(timing) == 2 and all(0 <= t["sim_share"] <= 1 for t in timing)
    print(f"grpo: 2 steps in {result.train_s:.1f} s; per step {[t['step_s'] for t in timing]} s, waiting on the "
          f"simulator {[t['sim_share'] for t in timing]}; rewards {sorted(by_answer.values())}")


def _env():
    import os

    return dict(os.environ, PYTHONPATH=str(ROOT))


def test_the_scripts_check_their_command_line(tmp_path):
    for script in ("train_grpo.py", "train_sft.py"):
        run = subprocess.run([sys.executable, str(ROOT / "scripts" / script), "model=x", "dataset=y", "stepz=2"],
                             capture_output=True, text=True, cwd=ROOT, env=_env())
        assert run.returncode == 2 and "'stepz': not a key" in run.stderr and "did you mean steps=?" in run.stderr, run.stderr
        assert len(run.stderr.strip().splitlines()) == 1, run.stderr
    run = subprocess.run([sys.executable, str(ROOT / "scripts" / "train_grpo.py"), "model=x", f"dataset={tmp_path}", "steps=two"],
                         capture_output=True, text=True, cwd=ROOT, env=_env())
    assert run.returncode == 2 and "steps" in run.stderr, run.stderr
