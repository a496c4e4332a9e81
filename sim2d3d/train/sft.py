"""Supervised fine-tuning on a dataset's oracle answers (TRL's SFTTrainer, completion-only loss).

The rows are prompt / completion chat messages with their image (:func:`sim2d3d.train.data.load_rows`),
so the loss covers the answer only and the model learns to answer the prompt exactly as the policy
asks it. ``scripts/train_sft.py model=DIR dataset=DIR steps=N out=DIR``.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from typing import ClassVar

from sim2d3d.config.load import int_at_least, positive

from sim2d3d.train.result import TrainResult, last_loss


@dataclass
class SFTSettings:
    """`scripts/train_sft.py` keys (`rules`: their valid values, checked before any model is loaded)."""

    rules: ClassVar[tuple] = (
        ("steps", int_at_least(1), "an integer >= 1"), ("lr", positive, "a finite number > 0"),
        ("batch_size", int_at_least(1, 1 << 16), "an integer in 1..65536"), ("limit", int_at_least(1), "an integer >= 1"),
        ("seed", int_at_least(0, 2 ** 32 - 1), "an integer in 0..2**32-1"),
        ("logging_steps", int_at_least(1), "an integer >= 1"), ("save_steps", int_at_least(0), "an integer >= 0"))

    model: str = ""  # the checkpoint folder to start from
    dataset: str = ""  # a python -m sim2d3d.dataset format=hf folder
    out: str = "outputs/sft"  # the trained checkpoint, train_log.jsonl, train_summary.json
    split: str = "train"
    limit: int | None = None  # first N rows only
    steps: int = 100  # optimizer steps
    lr: float = 1e-5
    batch_size: int = 4  # rows per step (per device)
    seed: int = 0
    bf16: bool = False
    logging_steps: int = 10
    save_steps: int = 0  # a checkpoint-N folder every N steps (0: none); a rerun resumes from the last


def train_sft(s: SFTSettings) -> TrainResult:
    """Fine-tunes `s.model` on `s.dataset` for `s.steps` steps; writes the checkpoint to `s.out`."""
    from sim2d3d.train.checkpoint import accelerator_present, last_checkpoint, load_model, load_weights_from, save_args, save_run
    from sim2d3d.train.data import load_rows

    if int(s.steps) < 1:
        raise ValueError(f"steps must be >= 1, got {s.steps}")
    rows = load_rows(s.dataset, s.split, s.limit).select_columns(["prompt", "completion", "image"])
    model, processor = load_model(s.model, bf16=s.bf16)
    from trl import SFTConfig, SFTTrainer

    args = SFTConfig(output_dir=str(s.out), max_steps=int(s.steps), per_device_train_batch_size=int(s.batch_size),
                     learning_rate=float(s.lr), lr_scheduler_type="constant", warmup_steps=0, seed=int(s.seed),
                     logging_steps=int(s.logging_steps), report_to=[], bf16=bool(s.bf16), **save_args(s.save_steps),
                     max_length=None, dataloader_num_workers=0, disable_tqdm=True,
                     dataloader_pin_memory=accelerator_present())
    trainer = SFTTrainer(model=model, args=args, train_dataset=rows, processing_class=processor)
    resume = last_checkpoint(s.out) if int(s.save_steps) > 0 else None
    if resume:
        load_weights_from(model, resume)
    t0 = time.perf_counter()
    trainer.train(resume_from_checkpoint=resume)
    train_s = time.perf_counter() - t0
    loss = last_loss(trainer.state.log_history)
    save_run(trainer, processor, s.out, {"settings": asdict(s), "rows": len(rows), "train_s": round(train_s, 2),
                                          "final_loss": loss, "resumed_from": resume})
    return TrainResult(str(s.out), int(s.steps), train_s, loss)
