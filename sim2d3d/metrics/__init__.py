"""Open-loop metrics: IoU, DFD, HD, RMSE, endpoint error, and their aggregation."""

from .aggregate import PENALTY_CANONICAL, AnswerScore, aggregate, score_answer, trace_metrics
from .box import box_from_xywh, iou
from .report import format_table
from .trajectory import RMSE_MODES, dfd, directed_hausdorff, endpoint_error, hausdorff, resample_arclength, rmse

__all__ = [
    "PENALTY_CANONICAL",
    "RMSE_MODES",
    "AnswerScore",
    "aggregate",
    "box_from_xywh",
    "dfd",
    "directed_hausdorff",
    "endpoint_error",
    "format_table",
    "hausdorff",
    "iou",
    "resample_arclength",
    "rmse",
    "score_answer",
    "trace_metrics",
]
