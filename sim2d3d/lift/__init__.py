"""Lifting: canonical 2D answers + depth buffer + camera model -> 3D points with flags."""

from sim2d3d.lift.depth import CameraView, LiftResult, lift_answer, robust_depth
from sim2d3d.lift.object_estimate import ObjectInBox, estimate_object_in_box

__all__ = ["CameraView", "LiftResult", "ObjectInBox", "estimate_object_in_box", "lift_answer", "robust_depth"]
