"""Group-relative advantages (GRPO): ``A_i = (r_i - mean_G) / (std_G + eps)`` per prompt group."""

from __future__ import annotations

import numpy as np


def group_relative_advantages(rewards, group_size: int, eps: float = 1e-4, *, ddof: int = 1) -> np.ndarray:
    """Advantages for rewards laid out as consecutive groups of ``group_size`` responses per prompt.

    ``ddof=1`` (sample std) matches TRL's GRPOTrainer (``torch.std``); ``ddof=0`` is the population
    std.  A group with equal rewards gets advantages 0 (``eps`` keeps the division finite).
    """
    r = np.asarray(rewards, dtype=float).ravel()
    if group_size < 1 or r.size % group_size:
        raise ValueError(f"{r.size} rewards do not split into groups of {group_size}")
    g = r.reshape(-1, group_size)
    mean = g.mean(axis=1, keepdims=True)
    std = g.std(axis=1, ddof=ddof, keepdims=True) if group_size > ddof else np.zeros_like(mean)
    return ((g - mean) / (std + eps)).ravel()
