"""Loading a Qwen2.5-VL-style checkpoint for training (on the device torch sees), and writing the
trained one with its log."""

from __future__ import annotations

import json
from pathlib import Path


def accelerator_present() -> bool:
    """Whether torch sees a GPU (pinned host memory only helps copies to one)."""
    import torch

    return bool(torch.cuda.is_available())


def load_model(model_dir: str, *, bf16: bool = False):
    """(model, processor) of a local image-text-to-text checkpoint folder (nothing downloads)."""
    from sim2d3d.policies.hf import _check_local, _load, import_torch

    torch, _ = import_torch()
    from transformers import AutoModelForImageTextToText, AutoProcessor

    try:
        _check_local(str(model_dir))
        processor = _load(AutoProcessor, str(model_dir), {"local_files_only": True})
        dtype = torch.bfloat16 if bf16 else torch.float32
        model = _load(AutoModelForImageTextToText, str(model_dir), {"local_files_only": True, "dtype": dtype})
    except ValueError as e:  # the hf policy's messages name its key
        raise ValueError(str(e).replace("policy.model:", "model:", 1)) from None
    return model, processor


def save_run(trainer, processor, out: str | Path, summary: dict) -> Path:
    """The trained model + processor in `out` (a checkpoint folder policy=hf and `transformers serve`
    load), TRL's log history as `out/train_log.jsonl` and `summary` as `out/train_summary.json`."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    trainer.save_model(str(out))
    processor.save_pretrained(str(out))
    with open(out / "train_log.jsonl", "w", encoding="utf-8") as f:
        for entry in trainer.state.log_history:
            f.write(json.dumps(entry) + "\n")
    (out / "train_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return out


def last_checkpoint(out: str | Path) -> str | None:
    """The newest `out/checkpoint-N` folder a Trainer wrote (its state, to resume from), or None."""
    found = []
    for p in Path(out).glob("checkpoint-*"):
        step = p.name.split("-", 1)[1]
        if p.is_dir() and step.isdigit() and (p / "trainer_state.json").is_file():
            found.append((int(step), p))
    return str(max(found)[1]) if found else None


def checkpoint_step(path: str | None) -> int:
    """The step of a `checkpoint-N` folder (0 for None: a fresh start)."""
    return int(Path(path).name.split("-", 1)[1]) if path else 0


def save_args(save_steps: int) -> dict:
    """TrainingArguments for `save_steps` (0: no checkpoints; N: a full checkpoint every N steps, all kept,
    so a rerun resumes from the last and every one can be evaluated)."""
    if int(save_steps) > 0:
        return {"save_strategy": "steps", "save_steps": int(save_steps), "save_total_limit": None}
    return {"save_strategy": "no"}


def load_weights_from(model, checkpoint_dir: str) -> None:
    """`model`'s weights replaced by a Trainer checkpoint's. The Trainer's own resume loads the state dict
    by the in-memory names, which the hub layout it saved under does not match (nothing is loaded,
    only a warning), so the weights are read the way from_pretrained reads them; the model keeps its
    name (GRPO's reference model stays the starting checkpoint)."""
    from transformers import AutoModelForImageTextToText

    saved = AutoModelForImageTextToText.from_pretrained(checkpoint_dir, local_files_only=True, dtype=model.dtype)
    missing, unexpected = model.load_state_dict(saved.state_dict(), strict=False)
    if unexpected or [k for k in missing if not k.endswith("lm_head.weight")]:
        raise ValueError(f"checkpoint {checkpoint_dir} does not fit the model (missing {missing[:3]}, unexpected "
                         f"{unexpected[:3]})")
