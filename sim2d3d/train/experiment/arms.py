"""The five arms: SFT on all training rows, SFT on half of them, and arm 2 + GRPO with the open-loop
rewards, with SimReward + format, and with both. Each arm's seed and compute budget are its result."""

from __future__ import annotations

import json
from pathlib import Path
from typing import NamedTuple

from sim2d3d.train.experiment.data import Context, base_model_dir, dataset_dir
from sim2d3d.train.experiment.stages import torch_threads


class Arm(NamedTuple):
    name: str
    label: str  # what the table calls it
    kind: str  # sft | grpo
    data: str  # the set it trains on (train | half)
    rewards: dict  # GRPO reward weights (sim2d3d.train.grpo keys); {} for SFT


OPEN_LOOP = {"format": 1.0, "affordance": 1.0, "trajectory": 1.0}
"""The seed's open-loop rewards: format, IoU of the box, the trace's DFD/HD/RMSE score (sim2d3d.rewards)."""

ARMS = (
    Arm("sft_all", "1 SFT, all rows", "sft", "train", {}),
    Arm("sft_half", "2 SFT, half", "sft", "half", {}),
    Arm("grpo_open", "3 half + GRPO open-loop", "grpo", "half", dict(OPEN_LOOP, sim=0.0)),
    Arm("grpo_sim", "4 half + GRPO SimReward + format", "grpo", "half", {"sim": 1.0, "format": 1.0}),
    Arm("grpo_both", "5 half + GRPO both", "grpo", "half", dict(OPEN_LOOP, sim=1.0)),
)
ARM_NAMES = tuple(a.name for a in ARMS)
GRPO_START = "sft_half"
"""GRPO arms start from arm 2's checkpoint."""


def arm(name: str) -> Arm:
    return next(a for a in ARMS if a.name == name)


def arm_dir(ctx: Context, name: str) -> Path:
    return ctx.out / "arms" / name


def save_steps(steps: int, points: int) -> int:
    """Checkpoint spacing giving about `points` checkpoints (the learning curves' val points)."""
    return max(1, int(steps) // max(1, int(points)))


def train_arm(ctx: Context, name: str) -> dict:
    """Trains arm `name` (resuming its last checkpoint); returns its seed, budget and wall time."""
    a, s, out = arm(name), ctx.s, arm_dir(ctx, name)
    if a.kind == "sft":
        from sim2d3d.train.sft import SFTSettings, train_sft

        st = SFTSettings(model=str(base_model_dir(ctx)), dataset=str(dataset_dir(ctx, a.data)), out=str(out),
                         steps=int(s.sft_steps), lr=float(s.sft_lr), batch_size=int(s.sft_batch), seed=int(s.sft_seed),
                         logging_steps=max(1, int(s.sft_steps) // 50), save_steps=save_steps(s.sft_steps, s.curve_points))
        with torch_threads(s.sft_threads):  # SFT has no simulator beside it: every core by default
            result = train_sft(st)
        budget = {"steps": st.steps, "batch_size": st.batch_size, "rows_seen": st.steps * st.batch_size}
        start = "untrained"
    else:
        from sim2d3d.train.grpo import GRPOSettings, train_grpo

        weights = {k: 0.0 for k in ("sim", "format", "path", "affordance", "endpoint", "trajectory")}
        weights.update(a.rewards)
        st = GRPOSettings(model=str(arm_dir(ctx, GRPO_START)), dataset=str(dataset_dir(ctx, a.data)), out=str(out),
                          steps=int(s.grpo_steps), num_generations=int(s.num_generations),
                          batch_size=int(s.grpo_prompts) * int(s.num_generations), lr=float(s.grpo_lr),
                          beta=float(s.beta), max_completion_length=int(s.grpo_max_completion),
                          temperature=float(s.temperature), seed=int(s.grpo_seed), sim_workers=int(s.sim_workers),
                          save_steps=save_steps(s.grpo_steps, s.curve_points), **weights)
        result = train_grpo(st)
        budget = {"steps": st.steps, "prompts_per_step": int(s.grpo_prompts), "num_generations": st.num_generations,
                  "completions": st.steps * st.batch_size, "max_completion_length": st.max_completion_length}
        start = GRPO_START
    summary = json.loads((out / "train_summary.json").read_text())
    return {"arm": name, "label": a.label, "kind": a.kind, "data": a.data, "rows": summary["rows"], "start": start,
            "seed": int(st.seed), "lr": float(st.lr), "rewards": a.rewards, "budget": budget,
            "train_s": round(result.train_s, 2), "final_loss": result.final_loss,
            "resumed_from": summary.get("resumed_from"), "checkpoint": str(out)}


def loss_curve(ctx: Context, name: str) -> list[tuple[int, float]]:
    """(step, training loss) of an arm's TRL log."""
    return [(e["step"], e["loss"]) for e in _log(ctx, name) if "loss" in e]


def reward_curve(ctx: Context, name: str) -> list[dict]:
    """Per logged GRPO step: `step`, `reward` (the weighted sum's mean) and each `rewards/<f>/mean`."""
    keep = lambda k: k == "reward" or (k.startswith("rewards/") and k.endswith("/mean"))  # noqa: E731
    return [{"step": e["step"], **{k: v for k, v in e.items() if keep(k)}} for e in _log(ctx, name) if "reward" in e]


def _log(ctx: Context, name: str) -> list[dict]:
    path = arm_dir(ctx, name) / "train_log.jsonl"
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()] if path.is_file() else []
