"""TRL-compatible reward callables: ``reward(completions, **columns) -> list[float | None]``.

They drop into ``trl.GRPOTrainer(reward_funcs=[...])`` unchanged: TRL calls each with the batch's
``completions`` (plain strings, or chat messages ``[{"role": "assistant", "content": ...}]`` for
conversational datasets) and every dataset column as a keyword list.  Columns read here (one
value per completion; a scalar is broadcast):

- ``gt_box``: xyxy list or ShareRobot ``{x, y, width, height}``; ``gt_trace``: ``[[x, y], ...]``
- ``image_size``: ``[W, H]`` (needed for pixel conventions); ``convention`` of the completions and
  ``gt_convention`` of the ground truth (defaults from the ``RewardConfig``: ``norm1000``)
- ``task``: "affordance" | "trajectory" | "both" (only ``format_reward`` uses it; otherwise
  inferred from which ground truth is present)

A sample without the ground truth a function needs gets ``None`` (TRL's "not applicable",
ignored by its nan-sum over functions).  Other TRL keywords (``prompts``, ``completion_ids``,
``trainer_state`` ...) are ignored.
"""

from __future__ import annotations

from typing import Callable

from . import rlvr
from .rlvr import RewardConfig
from .text import completion_text


def _column(kwargs: dict, name: str, n: int) -> list:
    value = kwargs.get(name)
    if isinstance(value, (list, tuple)) and len(value) == n and not (name == "image_size" and _is_size(value)):
        return list(value)
    if name in ("gt_box", "gt_trace") and isinstance(value, (list, tuple)) and len(value) != n:
        raise ValueError(f"column {name!r} has {len(value)} rows for {n} completions")
    return [value] * n  # scalar (or one size / one ground truth for all) broadcast


def _is_size(value) -> bool:
    return len(value) == 2 and all(isinstance(v, (int, float)) for v in value)


def _rows(completions, kwargs):
    n = len(completions)
    cols = {k: _column(kwargs, k, n) for k in ("gt_box", "gt_trace", "image_size", "convention", "gt_convention", "task")}
    for i, c in enumerate(completions):
        yield completion_text(c), {k: v[i] for k, v in cols.items()}


def _kw(row) -> dict:
    return dict(image_size=row["image_size"], convention=row["convention"], gt_convention=row["gt_convention"])


def _kind(row) -> str | None:
    if row["task"]:
        return row["task"]
    has_box, has_trace = row["gt_box"] is not None, row["gt_trace"] is not None
    return {(True, False): "affordance", (False, True): "trajectory", (True, True): "both"}.get((has_box, has_trace))


def make_reward(name: str, cfg: RewardConfig = RewardConfig()) -> Callable:
    """A TRL reward callable for term ``name`` (see ``REWARD_NAMES``) with config ``cfg``."""
    if name not in REWARD_NAMES:
        raise ValueError(f"unknown reward {name!r}; valid: {', '.join(REWARD_NAMES)}")

    def one(text, row):
        if name.endswith("format_reward"):
            kind = {"affordance_format_reward": "affordance", "trajectory_format_reward": "trajectory"}.get(name)
            kind = kind or _kind(row)
            if kind is None:
                return None
            conv = row["convention"] or cfg.convention
            size = row["image_size"]
            return rlvr.format_reward(text, kind, cfg, convention=conv, image_size=size)
        if name in ("affordance_reward", "spatial_reward"):
            if row["gt_box"] is None:
                return None
            terms = rlvr.spatial_terms(text, row["gt_box"], cfg, **_kw(row))
            return terms["r_aff"] if name == "affordance_reward" else terms["total"]
        if row["gt_trace"] is None:
            return None
        terms = rlvr.trajectory_terms(text, row["gt_trace"], cfg, **_kw(row))
        key = {"dfd_reward": "r_dfd", "hd_reward": "r_hd", "rmse_reward": "r_rmse", "path_reward": "r_path",
               "endpoint_reward": "r_end", "trajectory_reward": "total"}[name]
        return terms[key]

    def reward(completions, **kwargs) -> list:
        return [one(text, row) for text, row in _rows(completions, kwargs)]

    reward.__name__ = reward.__qualname__ = name
    reward.__doc__ = f"TRL reward ``{name}`` (sim2d3d.rewards.trl; config {cfg})."
    return reward


REWARD_NAMES = (
    "format_reward",
    "affordance_format_reward",
    "trajectory_format_reward",
    "affordance_reward",
    "dfd_reward",
    "hd_reward",
    "rmse_reward",
    "path_reward",
    "endpoint_reward",
    "spatial_reward",
    "trajectory_reward",
)

format_reward = make_reward("format_reward")
affordance_format_reward = make_reward("affordance_format_reward")
trajectory_format_reward = make_reward("trajectory_format_reward")
affordance_reward = make_reward("affordance_reward")
dfd_reward = make_reward("dfd_reward")
hd_reward = make_reward("hd_reward")
rmse_reward = make_reward("rmse_reward")
path_reward = make_reward("path_reward")
endpoint_reward = make_reward("endpoint_reward")
spatial_reward = make_reward("spatial_reward")
trajectory_reward = make_reward("trajectory_reward")
