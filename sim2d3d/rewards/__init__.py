"""The seed's RLVR rewards (correct), TRL-compatible callables and GRPO advantages."""

from .advantage import group_relative_advantages
from .rlvr import (
    RewardConfig,
    distance_score,
    format_ok,
    format_reward,
    path_terms,
    spatial_reward,
    spatial_terms,
    trajectory_reward,
    trajectory_terms,
)

__all__ = [
    "RewardConfig",
    "distance_score",
    "format_ok",
    "format_reward",
    "group_relative_advantages",
    "path_terms",
    "spatial_reward",
    "spatial_terms",
    "trajectory_reward",
    "trajectory_terms",
]
