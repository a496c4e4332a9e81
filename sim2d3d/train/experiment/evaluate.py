"""Every policy through the same code: `python -m sim2d3d.sweep policy=hf` (greedy) on the test and
OOD seeds for the untrained floor and each arm's checkpoint, `policy=oracle` as the ceiling; the
learning curves' val sweeps of each saved checkpoint; `python -m sim2d3d.compare` on arms 2-5."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from sim2d3d.train.experiment.arms import ARM_NAMES, GRPO_START, arm, arm_dir
from sim2d3d.train.experiment.data import Context, base_model_dir, overrides, seeds

FLOOR, CEILING = "untrained", "oracle"
POLICIES = (FLOOR, *ARM_NAMES, CEILING)
EVAL_SETS = ("test", "ood")
COMPARED = ("sft_half", "grpo_open", "grpo_sim", "grpo_both")
"""Arms 2-5: the paired comparison of the GRPO rewards against their common start."""


def policy_model(ctx: Context, name: str) -> Path | None:
    """The checkpoint a policy name evaluates (None: the oracle)."""
    return None if name == CEILING else base_model_dir(ctx) if name == FLOOR else arm_dir(ctx, name)


def sweep_dir(ctx: Context, set_name: str, name: str) -> Path:
    return ctx.out / "eval" / set_name / name


def sweep(ctx: Context, set_name: str, model: Path | None, out: Path) -> dict:
    """One sweep of `model` (None: the oracle) on set `set_name`; its ALL row of summary.csv."""
    from sim2d3d.sweep.__main__ import main

    s = ctx.s
    policy = ["policy=oracle"] if model is None else [
        "policy=hf", f"policy.model={model}", "policy.device=cpu", f"policy.max_new_tokens={int(s.eval_max_new_tokens)}",
        f"policy.batch_size={int(s.eval_batch)}", "policy.cache=off"]
    argv = [f"scenes=[{','.join(s.scenes)}]", f"seeds=[{','.join(map(str, seeds(ctx, set_name)))}]", *policy,
            f"policy.preset={s.preset}", f"workers={int(s.eval_workers)}", f"out={out}", "progress=false", "plots=false",
            "sample_images=0", *overrides(ctx, set_name)]
    if main(argv) != 0:
        raise RuntimeError(f"python -m sim2d3d.sweep {' '.join(argv)} failed")
    return summary_row(out)


def summary_row(folder: Path, scene: str = "ALL") -> dict:
    """A sweep's summary.csv row for `scene` (numbers as floats)."""
    with open(Path(folder) / "summary.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["scene"] == scene:
                return {k: (v if k == "scene" else _num(v)) for k, v in row.items()}
    raise ValueError(f"{folder}/summary.csv has no row {scene!r}")


def _num(v: str):
    try:
        return float(v)
    except ValueError:
        return v


def evaluate(ctx: Context) -> dict:
    """Test and OOD sweeps of every policy (the floor, the five arms, the ceiling)."""
    return {set_name: {name: sweep(ctx, set_name, policy_model(ctx, name), sweep_dir(ctx, set_name, name))
                       for name in POLICIES} for set_name in EVAL_SETS}


def checkpoints(ctx: Context, name: str) -> list[tuple[int, Path]]:
    """(step, folder) of an arm's learning curve: its start (step 0), every checkpoint-N, its final model."""
    out = arm_dir(ctx, name)
    start = base_model_dir(ctx) if arm(name).kind == "sft" else arm_dir(ctx, GRPO_START)
    found = sorted((int(p.name.split("-", 1)[1]), p) for p in out.glob("checkpoint-*") if p.name.split("-", 1)[1].isdigit())
    final = int(json.loads((out / "train_summary.json").read_text())["settings"]["steps"])
    return [(0, start), *((step, p) for step, p in found if step != final), (final, out)]  # the last one is the final model


def curves(ctx: Context) -> dict:
    """Val sweeps of every arm's checkpoints (a folder shared between arms is swept once)."""
    done: dict[str, dict] = {}
    table = {}
    for name in ARM_NAMES:
        rows = []
        for step, model in checkpoints(ctx, name):
            key = str(Path(model).resolve())
            if key not in done:
                tag = FLOOR if model == base_model_dir(ctx) else f"{Path(model).parent.name}-{Path(model).name}"
                done[key] = sweep(ctx, "val", model, ctx.out / "curves" / tag)
            row = done[key]
            rows.append({"step": step, "success_rate": row["success_rate"], "iou": row["iou"],
                         "answer_failure_rate": row["answer_failure_rate"]})
        table[name] = rows
    return table


def compare(ctx: Context) -> dict:
    """`python -m sim2d3d.compare` on arms 2-5, per eval set; its verdict lines."""
    from sim2d3d.compare.__main__ import main

    made = {}
    for set_name in EVAL_SETS:
        out = ctx.out / "compare" / set_name
        argv = [*(str(sweep_dir(ctx, set_name, n)) for n in COMPARED), f"names=[{','.join(COMPARED)}]", f"out={out}",
                "plots=true"]
        if main(argv) != 0:
            raise RuntimeError(f"python -m sim2d3d.compare {' '.join(argv)} failed")
        made[set_name] = {"folder": str(out), "command": "python -m sim2d3d.compare " + " ".join(argv)}
    return made
