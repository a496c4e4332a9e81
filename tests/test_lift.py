"""Lifting against an analytic scene: a table plane z=0 with a raised block, seen by a pinhole camera."""

import numpy as np

from sim2d3d.camera import T_world_cam_look_at, intrinsics, pixel_grid, pixel_rays, project
from sim2d3d.lift import CameraView, lift_answer, robust_depth
from sim2d3d.lift.depth import rays_to_plane
from sim2d3d.parsing.coords import pixels_to_canonical

W, H = 160, 120


def _view(block_height=0.04):
    K = intrinsics(50.0, W, H)
    T = T_world_cam_look_at([1.2, 0.3, 0.9], [0.4, 0.0, 0.0])
    px = pixel_grid(W, H).reshape(-1, 2)
    origin, dirs = pixel_rays(px, K, T)
    # analytic ray casting: block top at z=block_height over x in [0.35,0.45], y in [-0.05,0.05]
    t_top = (block_height - origin[2]) / dirs[:, 2]
    hit_top = origin + t_top[:, None] * dirs
    on_top = (np.abs(hit_top[:, 0] - 0.4) <= 0.05) & (np.abs(hit_top[:, 1]) <= 0.05)
    t_table = -origin[2] / dirs[:, 2]
    t = np.where(on_top, t_top, t_table)
    pts = origin + t[:, None] * dirs
    depth = (np.linalg.inv(T) @ np.column_stack([pts, np.ones(len(pts))]).T)[2]
    return CameraView(depth.reshape(H, W).astype(np.float32), K, T), on_top.reshape(H, W)


def test_trace_points_lift_onto_the_table_and_rays_meet_the_working_plane():
    view, _ = _view()
    world = np.array([[0.6, 0.1, 0.0], [0.55, -0.1, 0.0], [0.7, 0.0, 0.0]])
    px, _ = project(world, view.K, view.T_world_cam)
    lift = lift_answer(view, None, pixels_to_canonical(px, (W, H)))
    assert lift.flags == ()
    assert np.allclose(lift.trace_surface_world, world, atol=3e-3)
    at = rays_to_plane(lift, 0.02)
    assert np.allclose(at[:, 2], 0.02)
    assert np.allclose(project(at, view.K, view.T_world_cam)[0], px, atol=1e-6)


def test_box_lift_sees_the_block_above_the_support():
    view, on_top = _view(0.04)
    rows, cols = np.nonzero(on_top)
    box_px = np.array([cols.min(), rows.min(), cols.max() + 1, rows.max() + 1], float)
    box_c = pixels_to_canonical(box_px.reshape(2, 2), (W, H)).ravel()
    lift = lift_answer(view, box_c, None, ring_px=6)
    assert abs(lift.support_z) < 2e-3
    assert np.isclose(np.percentile(lift.box_points_world[:, 2], 95), 0.04, atol=2e-3)


def test_out_of_image_and_missing_depth_are_flagged_not_raised():
    view, _ = _view()
    depth = view.depth.copy()
    depth[:, :20] = np.inf  # background
    view = view._replace(depth=depth)
    trace = np.array([[-50.0, 500.0], [1500.0, 20.0], [50.0, 500.0], [np.nan, 3.0]])
    lift = lift_answer(view, np.array([2000.0, 2000.0, 2100.0, 2100.0]), trace)
    assert "box_out_of_image" in lift.flags
    assert {"trace_out_of_image:0", "trace_out_of_image:1", "trace_out_of_image:3", "trace_missing_depth:2"} <= set(lift.flags)


def test_robust_depth_ignores_holes():
    d = np.full((10, 10), 2.0)
    d[5, 5] = np.inf
    d[4, 4] = 100.0
    assert robust_depth(d, np.array([[5.5, 5.5]]), 1)[0] == 2.0
    assert np.isnan(robust_depth(np.full((4, 4), np.inf), np.array([[1.0, 1.0]]), 1)[0])
