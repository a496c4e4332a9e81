"""Overlay picture: ground truth vs prediction vs what the robot actually did, on the prompt image."""

from __future__ import annotations

import cv2
import numpy as np

from sim2d3d.report.image_file import write_image

GT_BGR = (60, 200, 60)  # green
PRED_BGR = (40, 90, 255)  # orange-red
EXEC_BGR = (255, 170, 40)  # blue


def _pt(p) -> tuple[int, int]:
    return int(round(float(p[0]))), int(round(float(p[1])))


def _finite(points) -> np.ndarray:
    pts = np.asarray(points, float).reshape(-1, 2)
    return pts[np.all(np.isfinite(pts), axis=1)]


def _draw_box(img, box_px, color, label):
    if box_px is None or not np.all(np.isfinite(box_px)):
        return
    x0, y0, x1, y1 = np.clip(np.asarray(box_px, float), -1e4, 1e4)
    cv2.rectangle(img, _pt((x0, y0)), _pt((x1, y1)), color, 2, cv2.LINE_AA)
    cv2.putText(img, label, _pt((x0, max(y0 - 4, 10))), cv2.FONT_HERSHEY_SIMPLEX, 0.45, color, 1, cv2.LINE_AA)


def _draw_trace(img, pts_px, color, dots: bool):
    pts = np.clip(_finite(pts_px), -1e4, 1e4)
    if len(pts) == 0:
        return
    cv2.polylines(img, [np.round(pts).astype(np.int32)], False, color, 2, cv2.LINE_AA)
    if dots:
        for i, p in enumerate(pts):
            cv2.circle(img, _pt(p), 4, color, -1, cv2.LINE_AA)
        cv2.circle(img, _pt(pts[0]), 7, color, 2, cv2.LINE_AA)  # start marker


def draw_overlay(rgb, *, gt_box_px=None, gt_trace_px=None, pred_box_px=None, pred_trace_px=None,
                 exec_path_px=None, title: str = "") -> np.ndarray:
    """RGB image with GT (green), predicted (orange) box + trace and the executed TCP path (blue)."""
    img = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2BGR)
    _draw_trace(img, exec_path_px if exec_path_px is not None else [], EXEC_BGR, dots=False)
    _draw_box(img, gt_box_px, GT_BGR, "GT")
    _draw_trace(img, gt_trace_px if gt_trace_px is not None else [], GT_BGR, dots=True)
    _draw_box(img, pred_box_px, PRED_BGR, "pred")
    _draw_trace(img, pred_trace_px if pred_trace_px is not None else [], PRED_BGR, dots=True)
    legend = [("ground truth", GT_BGR), ("prediction", PRED_BGR), ("executed TCP", EXEC_BGR)]
    for i, (text, color) in enumerate(legend):
        y = img.shape[0] - 12 - 18 * i
        cv2.rectangle(img, (8, y - 10), (20, y + 2), color, -1)
        cv2.putText(img, text, (26, y), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1, cv2.LINE_AA)
    if title:
        cv2.putText(img, title, (8, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
    return cv2.cvtColor(img, cv2.COLOR_BGR2RGB)


def before_after(prompt_rgb, final_rgb, *, title: str = "", **geometry) -> np.ndarray:
    """Side by side: the prompt image with GT, prediction and executed path | the final frame."""
    left = draw_overlay(prompt_rgb, title="before (what the model saw)", **geometry)
    right = draw_overlay(final_rgb, exec_path_px=geometry.get("exec_path_px"), title="after")
    out = np.concatenate([left, right], axis=1)
    if title:
        bar = np.full((26, out.shape[1], 3), 30, np.uint8)
        cv2.putText(bar, title, (8, 18), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
        out = np.concatenate([bar, out], axis=0)
    return out


def write_png(path, rgb) -> None:
    """Writes an RGB uint8 image as PNG."""
    if not write_image(path, cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2BGR)):
        raise OSError(f"could not write {path}")
