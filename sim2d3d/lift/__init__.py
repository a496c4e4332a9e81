"""Lifting: canonical 2D answers + depth buffer + camera model -> 3D points with flags."""

from sim2d3d.lift.depth import CameraView, LiftResult, lift_answer, robust_depth

__all__ = ["CameraView", "LiftResult", "lift_answer", "robust_depth"]
