"""Group-relative advantages (GRPO): ``A_i = (r_i - mean_G) / (std_G + eps)`` per prompt group."""

from __future__ import annotations

import math
import numbers
import warnings

import numpy as np


def _check(group_size, eps, ddof) -> None:
    if isinstance(group_size, bool) or not isinstance(group_size, numbers.Integral) or group_size < 1:
        raise ValueError(f"group_size must be an integer >= 1, got {group_size!r}")
    if isinstance(eps, bool) or not isinstance(eps, numbers.Real) or not (math.isfinite(eps) and eps > 0):
        raise ValueError(f"eps must be a finite number > 0 (it keeps the division finite), got {eps!r}")
    if ddof not in (0, 1) or isinstance(ddof, bool):
        raise ValueError(f"ddof must be 0 (population std) or 1 (sample std, as TRL), got {ddof!r}")


def group_relative_advantages(rewards, group_size: int, eps: float = 1e-4, *, ddof: int = 1) -> np.ndarray:
    """Advantages for rewards laid out as consecutive groups of ``group_size`` responses per prompt.

    ``ddof=1`` (sample std) matches TRL's GRPOTrainer (``torch.std``); ``ddof=0`` is the population
    std.  A group with equal rewards gets advantages 0 (``eps`` keeps the division finite).  A reward
    that is None or not finite (SimReward's ``error_reward=None``: TRL's "not applicable") gets
    advantage 0 and is left out of its group's mean and std.
    """
    _check(group_size, eps, ddof)
    r = np.asarray(rewards, dtype=float).ravel()  # None: NaN
    if r.size % group_size:
        raise ValueError(f"{r.size} rewards do not split into groups of {group_size}")
    g = r.reshape(-1, int(group_size))
    known = np.isfinite(g)
    x = np.where(known, g, np.nan)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # a group without a known reward (or just one)
        mean = np.nanmean(x, axis=1, keepdims=True)
        std = np.nanstd(x, axis=1, ddof=ddof, keepdims=True)
    std = np.where(known.sum(axis=1, keepdims=True) > ddof, std, 0.0)
    return np.where(known, (x - mean) / (std + eps), 0.0).ravel()
