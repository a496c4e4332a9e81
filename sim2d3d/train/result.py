"""What a training run returns (SFT and GRPO alike), and the loss it reports."""

from __future__ import annotations

from typing import NamedTuple


class TrainResult(NamedTuple):
    out: str
    steps: int
    train_s: float  # wall time of trainer.train() [s]
    final_loss: float | None  # the last logged training loss


def last_loss(history: list) -> float | None:
    losses = [e["loss"] for e in history if "loss" in e]
    return float(losses[-1]) if losses else None
