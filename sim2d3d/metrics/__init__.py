"""Open-loop metrics (IoU, DFD, HD, RMSE, endpoint error), their registry, and their aggregation."""

from .aggregate import PENALTY_CANONICAL, AnswerScore, aggregate, result_score, score_answer
from .box import box_from_xywh, iou
from .compute import box_metrics, episode_metrics, trace_metrics
from .registry import METRICS, Metric, register, registered, unregister
from .report import format_table
from .trajectory import RMSE_MODES, dfd, directed_hausdorff, endpoint_error, hausdorff, resample_arclength, rmse

__all__ = [
    "METRICS",
    "PENALTY_CANONICAL",
    "RMSE_MODES",
    "AnswerScore",
    "Metric",
    "aggregate",
    "box_from_xywh",
    "box_metrics",
    "dfd",
    "directed_hausdorff",
    "endpoint_error",
    "episode_metrics",
    "format_table",
    "hausdorff",
    "iou",
    "register",
    "registered",
    "resample_arclength",
    "result_score",
    "rmse",
    "score_answer",
    "trace_metrics",
    "unregister",
]
