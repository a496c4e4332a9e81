"""GRPO (TRL's GRPOTrainer) with the simulation-verified reward and the open-loop rewards.

Each reward is its own TRL reward function, weighted by ``GRPOConfig.reward_weights``, so TRL logs
each (``rewards/sim_reward/mean``, ``rewards/format_reward/mean``, ...). The defaults are the seed's
recipe (8 generations, beta 0.04, lr 1e-6, max completion 256); ``use_vllm=true`` generates through
vLLM (TRL's ``vllm_mode`` colocate / server). Besides the checkpoint and TRL's log, ``out`` gets
``sim_steps.jsonl``: per optimizer step its wall time and the time spent waiting on the simulator.
``scripts/train_grpo.py model=DIR dataset=DIR steps=N out=DIR``.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import ClassVar

from sim2d3d.config.load import int_at_least, non_negative, one_of, positive

from sim2d3d.train.checkpoint import accelerator_present, checkpoint_step, last_checkpoint, load_weights_from, save_args
from sim2d3d.train.result import TrainResult, last_loss

OPEN_LOOP = {"format": "format_reward", "path": "path_reward", "affordance": "affordance_reward",
             "endpoint": "endpoint_reward", "trajectory": "trajectory_reward"}
"""Weight keys of the open-loop rewards (sim2d3d.rewards.trl) and the functions they weight."""


@dataclass
class GRPOSettings:
    """`scripts/train_grpo.py` keys. Reward weights: 0 leaves that function out (`rules`: the valid
    values, checked before any model is loaded)."""

    rules: ClassVar[tuple] = (
        ("steps", int_at_least(1), "an integer >= 1"), ("limit", int_at_least(1), "an integer >= 1"),
        *((w, non_negative, "a finite number >= 0") for w in ("sim", *OPEN_LOOP, "sim_success", "sim_progress", "beta")),
        ("sim_workers", int_at_least(1, 1024), "an integer in 1..1024"), ("sim_backend", one_of(("local", "ray")), "local or ray"),
        ("sim_timeout_s", positive, "a finite number > 0 [s]"),
        ("num_generations", int_at_least(2, 1024), "an integer in 2..1024 (GRPO compares a group)"),
        ("batch_size", int_at_least(1, 1 << 16), "an integer in 1..65536"), ("lr", positive, "a finite number > 0"),
        ("max_completion_length", int_at_least(1, 1 << 20), "an integer in 1..1048576 [tokens]"),
        ("temperature", positive, "a finite number > 0"), ("vllm_mode", one_of(("colocate", "server")), "colocate or server"),
        ("seed", int_at_least(0, 2 ** 32 - 1), "an integer in 0..2**32-1"), ("logging_steps", int_at_least(1), "an integer >= 1"),
        ("save_steps", int_at_least(0), "an integer >= 0"))

    model: str = ""  # the checkpoint folder to start from
    dataset: str = ""  # a python -m sim2d3d.dataset format=hf folder
    out: str = "outputs/grpo"
    split: str = "train"
    limit: int | None = None  # first N rows only
    steps: int = 100  # optimizer steps
    sim: float = 1.0  # weight of SimReward (success and progress in simulation)
    format: float = 0.5
    path: float = 0.5
    affordance: float = 0.0
    endpoint: float = 0.0
    trajectory: float = 0.0
    sim_workers: int = 2  # simulation worker processes (or Ray tasks in flight)
    sim_backend: str = "local"  # local | ray
    sim_success: float = 1.0  # SimReward's mix
    sim_progress: float = 0.5
    sim_timeout_s: float = 120.0
    num_generations: int = 8  # completions per prompt (the group)
    batch_size: int = 8  # completions per device per step (a multiple of num_generations)
    lr: float = 1e-6
    beta: float = 0.04  # KL weight (0: no reference model)
    max_completion_length: int = 256
    temperature: float = 1.0
    use_vllm: bool = False
    vllm_mode: str = "colocate"  # colocate | server (trl vllm-serve)
    bf16: bool = False
    seed: int = 0
    logging_steps: int = 1
    save_steps: int = 0  # a checkpoint-N folder every N steps (0: none); a rerun resumes from the last


def reward_functions(s: GRPOSettings, sim_reward=None) -> tuple[list, list]:
    """(functions, weights): SimReward (when its weight is > 0) and each open-loop reward with weight > 0."""
    from sim2d3d.rewards.trl import make_reward

    funcs, weights = [], []
    if s.sim > 0:
        if sim_reward is None:
            raise ValueError("sim > 0 needs a SimReward")
        funcs.append(sim_reward)
        weights.append(float(s.sim))
    for key, name in OPEN_LOOP.items():
        if float(getattr(s, key)) > 0:
            funcs.append(make_reward(name))
            weights.append(float(getattr(s, key)))
    if not funcs:
        raise ValueError(f"every reward weight is 0 (sim, {', '.join(OPEN_LOOP)})")
    return funcs, weights


def make_sim_reward(s: GRPOSettings, out: Path):
    from sim2d3d.rewards import SimReward

    return SimReward(workers=int(s.sim_workers), backend=str(s.sim_backend), success=float(s.sim_success),
                     progress=float(s.sim_progress), timeout_s=float(s.sim_timeout_s), log_dir=str(out / "sim_log"))


def grpo_config(s: GRPOSettings, weights: list):
    from trl import GRPOConfig

    return GRPOConfig(
        output_dir=str(s.out), max_steps=int(s.steps), per_device_train_batch_size=int(s.batch_size),
        num_generations=int(s.num_generations), learning_rate=float(s.lr), beta=float(s.beta),
        max_completion_length=int(s.max_completion_length), temperature=float(s.temperature), top_p=1.0, top_k=0,
        reward_weights=weights, use_vllm=bool(s.use_vllm), vllm_mode=str(s.vllm_mode), bf16=bool(s.bf16),
        seed=int(s.seed), logging_steps=int(s.logging_steps), report_to=[], disable_tqdm=True, **save_args(s.save_steps),
        lr_scheduler_type="constant", warmup_steps=0, dataloader_num_workers=0,
        dataloader_pin_memory=accelerator_present())


def plain_generation_config(model, processor):
    """The checkpoint's special tokens only: its sampling defaults (Qwen's top_k=1, top_p=0.001) would
    be merged into TRL's sampling and make every completion of a group the same."""
    from transformers import GenerationConfig

    base, tok = model.generation_config, processor.tokenizer
    return GenerationConfig(eos_token_id=base.eos_token_id, bos_token_id=base.bos_token_id,
                            pad_token_id=base.pad_token_id if base.pad_token_id is not None else tok.pad_token_id)


def sim_share_callback(sim_reward, path: Path):
    """A TrainerCallback writing each step's wall time, simulator wait and what the simulator scored
    (`sim_completions` it scored, of them `sim_episodes` run in physics and `sim_invalid` refused by the
    parser; the rest came from its cache)
    to `path` (JSONL)."""
    from transformers import TrainerCallback

    class SimShare(TrainerCallback):
        def on_step_begin(self, args, state, control, **kw):
            self.t0, self.c0 = time.perf_counter(), _counters(sim_reward)

        def on_step_end(self, args, state, control, **kw):
            step_s = time.perf_counter() - self.t0
            wait_s, completions, episodes, invalid = (b - a for a, b in zip(self.c0, _counters(sim_reward)))
            with open(path, "a", encoding="utf-8") as f:
                f.write(json.dumps({"step": state.global_step, "step_s": round(step_s, 3), "sim_wait_s": round(wait_s, 3),
                                    "sim_share": round(wait_s / step_s, 4) if step_s > 0 else None,
                                    "sim_completions": completions, "sim_episodes": episodes,
                                    "sim_invalid": invalid}) + "\n")

    return SimShare()


def keep_steps_up_to(path: Path, step: int) -> None:
    """`path` (sim_steps.jsonl) with only the lines of steps <= `step` (a resume redoes the rest; 0: emptied)."""
    if not path.is_file():
        return
    kept = [line for line in path.read_text(encoding="utf-8").splitlines()
            if line.strip() and json.loads(line).get("step", step + 1) <= step]
    path.write_text("".join(line + "\n" for line in kept), encoding="utf-8")


def _counters(sim_reward) -> tuple[float, int, int, int]:
    """The simulator's wait [s], completions scored, episodes run and parser-refused completions so far
    (zeros without a SimReward)."""
    if sim_reward is None:
        return 0.0, 0, 0, 0
    st = sim_reward.stats
    return float(st.sim_wait_s), int(st.completions), int(st.episodes_run), int(st.invalid)


def train_grpo(s: GRPOSettings):
    """Runs `s.steps` GRPO steps from `s.model` on `s.dataset`; writes the checkpoint and logs to `s.out`."""
    from sim2d3d.train.checkpoint import load_model, save_run
    from sim2d3d.train.data import load_rows

    if int(s.steps) < 1:
        raise ValueError(f"steps must be >= 1, got {s.steps}")
    out = Path(s.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = load_rows(s.dataset, s.split, s.limit).remove_columns(["completion"])
    model, processor = load_model(s.model, bf16=s.bf16)
    model.generation_config = plain_generation_config(model, processor)
    sim_reward = make_sim_reward(s, out) if s.sim > 0 else None
    try:
        funcs, weights = reward_functions(s, sim_reward)
        from trl import GRPOTrainer

        resume = last_checkpoint(out) if int(s.save_steps) > 0 else None
        keep_steps_up_to(out / "sim_steps.jsonl", checkpoint_step(resume))
        if resume:
            load_weights_from(model, resume)
        trainer = GRPOTrainer(model=model, reward_funcs=funcs, args=grpo_config(s, weights), train_dataset=rows,
                              processing_class=processor, callbacks=[sim_share_callback(sim_reward, out / "sim_steps.jsonl")])
        t0 = time.perf_counter()
        trainer.train(resume_from_checkpoint=resume)
        train_s = time.perf_counter() - t0
        stats = asdict(sim_reward.stats) if sim_reward is not None else None
    finally:
        if sim_reward is not None:
            sim_reward.close()
    save_run(trainer, processor, out, {"settings": asdict(s), "rows": len(rows), "train_s": round(train_s, 2),
                                       "reward_functions": [f.__name__ for f in funcs], "reward_weights": weights,
                                       "sim_reward": stats, "resumed_from": resume})
    return TrainResult(str(out), int(s.steps), train_s, last_loss(trainer.state.log_history))
