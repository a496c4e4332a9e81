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
