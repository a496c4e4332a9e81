"""`execution.assist=refined`: the config key, the depth-only box snap, and that it reads no privileged state."""

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from sim2d3d.camera import unproject
from sim2d3d.config import ConfigError
from sim2d3d.config.load import load_config
from sim2d3d.lift import CameraView, lift_answer
from sim2d3d.lift.plane import fit_plane
from sim2d3d.lift.refine import depth_edges, refined_lift
from sim2d3d.parsing.coords import pixels_to_canonical
from sim2d3d.skills import get_skill
from sim2d3d.sweep.config import make_plan

# --- the config key ---------------------------------------------------------------------------


def test_default_is_literal_and_refined_is_accepted():
    assert load_config([]).execution.assist == "literal"
    assert load_config(["execution.assist=refined"]).execution.assist == "refined"


def test_an_unknown_mode_is_an_error_naming_the_valid_ones():
    with pytest.raises(ConfigError, match="execution.assist: expected one of literal, refined"):
        load_config(["execution.assist=snap"])
    r = subprocess.run([sys.executable, "-m", "sim2d3d.run", "execution.assist=snap"], capture_output=True, text=True)
    assert r.returncode == 2 and "literal, refined" in r.stderr


def test_both_modes_can_be_swept():
    plan = make_plan(["scenes=place_next_to", "seeds=0:2", "execution.assist=[literal,refined]", "sample_images=0"])
    got = sorted((s.seed, dict(s.swept)["execution.assist"]) for s in plan.specs)
    assert got == [(0, "literal"), (0, "refined"), (1, "literal"), (1, "refined")]


# --- the snap on a synthetic view -------------------------------------------------------------

W, H, F = 160, 120, 200.0
CAM_Z = 1.0  # camera 1 m above the table (z = 0), looking straight down


def _view(blocks) -> CameraView:
    """A top-down camera over a table at z=0; `blocks` are (x0, y0, x1, y1, height [m]) pixel rectangles."""
    K = np.array([[F, 0, W / 2], [0, F, H / 2], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # camera z down, image y along world -y
    T[2, 3] = CAM_Z
    depth = np.full((H, W), CAM_Z)
    for x0, y0, x1, y1, h in blocks:
        depth[y0:y1, x0:x1] = CAM_Z - h
    return CameraView(depth, K, T)


def _canon(box_px):
    return pixels_to_canonical(np.asarray(box_px, float).reshape(2, 2), (W, H)).ravel()


TRACE = np.array([[100.0, 500.0], [800.0, 500.0]])


def test_a_shifted_box_snaps_to_the_block_and_leaves_out_a_neighbour():
    block, neighbour = (60, 40, 80, 60, 0.05), (84, 40, 100, 60, 0.03)
    view = _view([block, neighbour])
    noisy = _canon([66, 46, 92, 68])  # off by 6 px, half over the neighbour
    lift = refined_lift(view, noisy, TRACE)
    assert "refined_box" in lift.flags
    # the block's pixels minus the one-pixel rim the depth edge takes
    np.testing.assert_allclose(lift.box_px, [61, 41, 79, 59])
    assert np.allclose(lift.box_points_world[:, 2], 0.05)  # only the block: no neighbour, no table
    assert lift.support_z == pytest.approx(0.0)
    np.testing.assert_allclose(lift.trace_px, lift_answer(view, noisy, TRACE).trace_px)  # trace untouched


def test_on_a_panel_the_snap_finds_the_cap_standing_out_of_it():
    """A box whose ring lies half on the table and half on a wide panel: the raised region is the
    panel (far larger than the box), so the search goes on above the panel's height and finds the cap."""
    # caps 6 mm proud of the panel: no depth edge between them, one raised region with the panel
    panel, cap, decoy = (30, 45, 130, 65, 0.04), (70, 50, 80, 60, 0.046), (100, 50, 110, 60, 0.046)
    view = _view([panel, cap, decoy])
    box = _canon([68, 49, 83, 63])
    assert lift_answer(view, box, TRACE).support_z == pytest.approx(0.0)  # the ring sees mostly table
    lift = refined_lift(view, box, TRACE, min_height_m=0.003)
    np.testing.assert_allclose(lift.box_px, [70, 50, 80, 60])  # the cap, not the decoy or the panel
    assert lift.support_z == pytest.approx(0.04) and np.allclose(lift.box_points_world[:, 2], 0.046)


def test_a_stepped_panel_is_searched_on_top_of_until_the_cap():
    """A wide plinth, a raised top on it and a cap on the top (steps under the depth-edge jump: one
    raised region): the first region is the plinth with all on it, its median is the plinth, the
    region above that is the top (still larger than the box), the one above the top's median the cap."""
    plinth, top, cap = (20, 30, 140, 90, 0.03), (60, 50, 100, 70, 0.038), (75, 55, 85, 65, 0.044)
    view = _view([plinth, top, cap])
    box = _canon([72, 52, 90, 68])
    lift = refined_lift(view, box, TRACE, min_height_m=0.003, max_area_ratio=1.0)
    np.testing.assert_allclose(lift.box_px, [75, 55, 85, 65])
    assert lift.support_z == pytest.approx(0.038) and np.allclose(lift.box_points_world[:, 2], 0.044)
    # with the default ratio the top (under 4x the box) is taken for the object: a cap is what a press needs
    np.testing.assert_allclose(refined_lift(view, box, TRACE, min_height_m=0.003).box_px, [60, 50, 100, 70])


def test_a_noisy_box_on_the_panel_between_caps_cut_out_by_depth_edges_finds_the_nearer_cap():
    """Caps 16 mm proud of their panel (over the 1 cm depth-edge jump: cut from the panel's region, holes
    in it) and a box 50 px wide centred on the panel next to the left cap: the panel is the nearest
    region and smaller than the box; the press searches on top of every region, within its bounding box,
    and finds the cap."""
    panel, left, right = (30, 45, 130, 65, 0.04), (70, 50, 80, 60, 0.056), (100, 50, 110, 60, 0.056)
    view = _view([panel, left, right])
    box = _canon([57, 32, 107, 82])  # centre (82, 57): on the panel, 2 px right of the left cap
    ratio = get_skill("press").refine_box_max_area_ratio
    lift = refined_lift(view, box, TRACE, min_height_m=0.003, max_area_ratio=ratio)
    np.testing.assert_allclose(lift.box_px, [71, 51, 79, 59])  # the left cap (less its depth-edge rim)
    assert lift.support_z == pytest.approx(0.04) and np.allclose(lift.box_points_world[:, 2], 0.056)
    panel_only = refined_lift(view, box, TRACE, min_height_m=0.003, max_area_ratio=1.0)
    assert panel_only.box_px[2] - panel_only.box_px[0] > 90  # a panel smaller than the box is taken for the object


def test_protrusion_finds_a_bar_standing_out_of_a_slanted_front():
    """A plane seen at a slant (depth 0.8-1.4 m across the image: no single "height" fits it) with a
    bar 4 cm proud of it: measured against the plane fitted around the box, the bar is the region."""
    v = _view([])
    gx, gy = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
    plane = 1.0 / (1.25 - 0.003 * gx + 0.002 * gy)  # inverse depth affine in pixels: a plane
    depth = plane.copy()
    depth[40:70, 60:68] -= 0.04
    view = v._replace(depth=depth)
    box = _canon([52, 36, 72, 76])
    lift = refined_lift(view, box, TRACE, min_height_m=0.015, measure="protrusion")
    np.testing.assert_allclose(lift.box_px, [60, 40, 68, 70])  # the whole bar: no depth-edge rim is cut off
    assert len(lift.box_points_world) == 8 * 30
    # the front's plane comes with it: the plane of the slanted front, through its points, towards the camera
    n, d = lift.front_plane_world[:3], lift.front_plane_world[3]
    front = unproject(np.stack([gx[0:30, 0:40].ravel(), gy[0:30, 0:40].ravel()], 1), plane[0:30, 0:40].ravel(),
                      view.K, view.T_world_cam)
    np.testing.assert_allclose(front @ n - d, 0.0, atol=1e-9)
    assert n @ (view.T_world_cam[:3, 3] - front[0]) > 0
    with pytest.raises(ValueError, match="not one of"):
        refined_lift(view, box, TRACE, measure="depth")


def test_a_handle_at_the_fronts_edge_is_found_and_its_posts_belong_to_it():
    """A front (40 cm from a top-down camera) ending at x = 75 px over a table far below, a bar 4 cm
    proud of it on two posts 2.5 cm proud, and a box off to the edge: the band around the box lies
    half on the table, yet the front's plane (RANSAC) is the reference, and the region is bar and
    posts together (a depth-edge cut would leave the post nearest the box centre on its own)."""
    front, bar, posts = (0, 0, 75, H, 0.6), (60, 40, 66, 80, 0.64), [(61, 36, 65, 40, 0.625), (61, 80, 65, 84, 0.625)]
    view = _view([front, bar, *posts])
    box = _canon([52, 62, 80, 96])  # centre (66, 79): nearest the lower post
    lift = refined_lift(view, box, TRACE, min_height_m=0.015, measure="protrusion")
    np.testing.assert_allclose(lift.box_px, [60, 36, 66, 84])
    np.testing.assert_allclose(lift.front_plane_world, [0, 0, 1, 0.6], atol=1e-9)  # the front, not the table


def test_fit_plane_ignores_outliers_and_faces_the_camera():
    rng = np.random.default_rng(3)
    n = np.array([0.3, 0.9, 0.1]) / np.linalg.norm([0.3, 0.9, 0.1])
    e1 = np.cross(n, [0, 0, 1.0]) / np.linalg.norm(np.cross(n, [0, 0, 1.0]))
    e2 = np.cross(n, e1)
    on = 0.2 * n + rng.uniform(-0.1, 0.1, (300, 1)) * e1 + rng.uniform(-0.1, 0.1, (300, 1)) * e2
    off = on[:200] + rng.choice([-1, 1], (200, 1)) * rng.uniform(0.01, 0.3, (200, 1)) * n  # 40 %, 1-30 cm off it
    plane = fit_plane(np.vstack([on, off]), toward=5 * n)
    np.testing.assert_allclose(plane, [*n, 0.2], atol=1e-9)
    np.testing.assert_allclose(fit_plane(on, toward=-5 * n), [*-n, -0.2], atol=1e-9)  # turned to the camera
    assert fit_plane(on[:2], toward=n) is None and fit_plane(rng.uniform(-1, 1, (100, 3)), toward=n) is None


def test_nothing_above_the_support_near_the_box_keeps_the_literal_lift():
    view = _view([(130, 90, 150, 110, 0.05)])  # far from the box
    box = _canon([20, 20, 40, 40])
    lift, literal = refined_lift(view, box, TRACE), lift_answer(view, box, TRACE)
    assert "refine_no_object" in lift.flags and "refined_box" not in lift.flags
    np.testing.assert_allclose(lift.box_px, literal.box_px)
    np.testing.assert_allclose(lift.box_points_world, literal.box_points_world)


def test_depth_edges_mark_jumps_and_missing_depth_only():
    d = np.ones((4, 5))
    d[1:3, 1:3] = 0.9
    d[3, 4] = np.inf
    e = depth_edges(d, 0.05)
    want = np.zeros((4, 5), bool)
    for i in range(4):
        for j in range(5):
            for di, dj in ((0, 1), (1, 0), (0, -1), (-1, 0)):
                a, b = i + di, j + dj
                if 0 <= a < 4 and 0 <= b < 5 and not abs(d[a, b] - d[i, j]) <= 0.05:
                    want[i, j] = True
    want |= ~np.isfinite(d)
    np.testing.assert_array_equal(e, want)


# --- refined mode reads no privileged state ----------------------------------------------------


class _Forbidden:
    """Stands in for privileged state: any use raises."""

    def __init__(self, what):
        object.__setattr__(self, "_what", what)

    def __getattr__(self, name):
        raise AssertionError(f"refined planning read privileged {self._what}.{name}")

    def __getitem__(self, key):
        raise AssertionError(f"refined planning indexed privileged {self._what}")

    def __array__(self, *a, **k):
        raise AssertionError(f"refined planning used privileged {self._what} as an array")


class _DepthOnly:
    """Frames with the depth image only (no RGB, no segmentation)."""

    def __init__(self, depth):
        self.depth = depth

    def __getattr__(self, name):
        raise AssertionError(f"refined planning read frames.{name}")


def _plans_equal(a, b):
    assert len(a.plan) == len(b.plan) and a.flags == b.flags and a.failure == b.failure
    for wa, wb in zip(a.plan, b.plan):
        np.testing.assert_array_equal(wa.position, wb.position)
        np.testing.assert_array_equal(wa.quat, wb.quat)
        assert (wa.gripper, wa.speed, wa.settle) == (wb.gripper, wb.speed, wb.settle)
    np.testing.assert_array_equal(a.path_world, b.path_world)


@pytest.mark.parametrize("scene", ["place_next_to", "wipe_table", "press_button", "open_drawer", "open_door",
                                   "insert_round_peg", "push_to_target"])
def test_the_refined_plan_is_built_from_the_lift_alone(scene):
    """The same plan with the scene's model, data, state, ground truth, RGB and segmentation replaced
    by objects that raise on any use: refinement sees the depth image, the camera and the answer only."""
    from sim2d3d.parsing import ParsedAnswer
    from sim2d3d.pipeline import stages
    from sim2d3d.pipeline.observe import prepare

    prep = prepare(load_config([f"scene={scene}", "seed=0"]))
    try:
        gt = prep.ground_truth
        rng = np.random.default_rng(0)
        box = np.asarray(gt.box, float) + rng.normal(0, 12, 4)  # ~8 px at 640 px: a noisy answer
        parsed = ParsedAnswer(box, np.asarray(gt.trace, float), "none", (), "canonical", "")
        full = stages.plan(prep, stages.lift(prep, parsed, "refined"), "refined")[0]
        ep = dataclasses.replace(prep.episode, model=_Forbidden("model"), data=_Forbidden("data"),
                                 state=_Forbidden("state"), affordance_geom_ids=_Forbidden("affordance_geom_ids"))
        blind = prep._replace(episode=ep, frames=_DepthOnly(prep.frames.depth.copy()), renderer=_Forbidden("renderer"),
                              ground_truth=_Forbidden("ground_truth"), expert=_Forbidden("expert"))
        lifted = stages.lift(blind, parsed, "refined")
        assert "refined_box" in lifted.flags
        _plans_equal(stages.plan(blind, lifted, "refined")[0], full)
        literal = stages.plan(prep, stages.lift(prep, parsed, "literal"))[0]
        assert not np.array_equal(literal.plan[1].position, full.plan[1].position)  # the snap moved the grasp
        if scene == "press_button":
            assert full.plan[1].stop_force_n > 0 and "guarded_press" in full.flags  # contact-terminated
        if scene == "insert_round_peg":
            searched = [w for w in full.plan if w.search_radius_m > 0]
            assert len(searched) == 1 and searched[0].stop_force_n > 0 and "guarded_insert" in full.flags
        with pytest.raises(AssertionError, match="privileged"):  # the stand-ins do catch a privileged read
            stages.expert_plan(blind)
    finally:
        prep.renderer.close()


# --- contact-terminated moves (the refined press) -----------------------------------------------


def test_a_guarded_descent_stops_on_the_table_and_an_unguarded_one_does_not():
    """Aimed 5 cm into the table: the guarded move stops with the closed fingers on the top (the hand
    force past the threshold), holds there and goes on with the plan; the same move unguarded keeps
    pushing and ends far below where the guarded one stopped (or fails)."""
    from test_execute import DOWN, T, build_scene

    from sim2d3d.execute import ExecConfig, Waypoint, execute
    from sim2d3d.execute.contact import HandForce

    m, d, info = build_scene("ours", box_xy=(0.3, 0.35))
    above, into = np.array([0.5, -0.1, T + 0.1]), np.array([0.5, -0.1, T - 0.05])
    stopped = []
    force = HandForce(m, info.hand_body)

    def watch(model, data, t):
        stopped.append((data.site_xpos[model.site(info.tcp_site).id][2], force(data)))

    plan = [Waypoint(above, DOWN, 0.0, 0.3, 0.2), Waypoint(into, DOWN, 0.0, 0.05, 0.2, 8.0),
            Waypoint(above, DOWN, 0.0, 0.1, 0.0)]
    r = execute(m, d, plan, info, ExecConfig(max_time=20.0), on_control_step=watch)
    assert r.ok, r.message
    z, f = np.array(stopped).T
    assert f.max() > 8.0  # the guard saw the contact it stops on
    lowest = z.min()
    assert T < lowest < T + 0.03  # fingertips (~1 cm under the TCP) on the table top, not 5 cm into it
    assert r.waypoint_errors[1] < 0.01 and r.waypoint_errors[2] < 0.01  # held where it stopped, then went on
    d2 = mujoco_data(m, info)
    r2 = execute(m, d2, [plan[0], plan[1]._replace(stop_force_n=0.0)], info, ExecConfig(max_time=20.0))
    assert r2.waypoint_errors[1] > 0.03  # unguarded: it stays pinned on the table, 5 cm from its goal ...
    assert force(d2) > 10 * 8.0  # ... pushing into it far harder than the guard allows


def mujoco_data(m, info):
    import mujoco

    from sim2d3d.robot import set_home

    d = mujoco.MjData(m)
    set_home(m, d, info)
    return d


def test_a_negative_stop_force_is_an_invalid_waypoint():
    from test_execute import DOWN, T, build_scene

    from sim2d3d.execute import Waypoint, execute

    m, d, info = build_scene("ours", box_xy=(0.3, 0.35))
    r = execute(m, d, [Waypoint(np.array([0.5, 0.0, T + 0.1]), DOWN, 0.0, 0.1, 0.0, -1.0)], info)
    assert r.status == "ik_failure" and "stop_force_n" in r.message


def test_the_spiral_search_is_bounded_and_evenly_spaced():
    from sim2d3d.execute.contact import spiral_offsets

    off = spiral_offsets(0.02, 0.005)
    r = np.hypot(*off.T)
    np.testing.assert_array_equal(off[0], [0.0, 0.0])  # the answer's own point first
    assert r.max() <= 0.02 + 1e-12 and r.max() > 0.02 - 0.005  # out to the radius, not beyond
    assert np.all(np.diff(r) > 0)  # outwards
    steps = np.linalg.norm(np.diff(off[1:], axis=0), axis=1)
    assert np.all(steps < 0.0055) and np.all(steps > 0.0045)  # ~5 mm apart along the spiral
    # the probes cover the disc: every point of it is within 1.1 steps of some probe
    g = np.stack(np.meshgrid(np.linspace(-0.02, 0.02, 41), np.linspace(-0.02, 0.02, 41)), -1).reshape(-1, 2)
    g = g[np.hypot(*g.T) <= 0.02]
    assert np.max(np.min(np.linalg.norm(g[:, None] - off[None], axis=2), axis=1)) <= 0.0055


# --- the pull along the front the depth shows (open_door, open_drawer) --------------------------


def _door(theta_deg, hinge=(0.35, -0.3), yaw=0.3, r_door=0.25, standoff=0.045, z=0.15):
    """Bar-axis points (N, 3) of a door of half-width `r_door` hinged at `hinge` on a front whose outward
    normal at rest is (-sin yaw, cos yaw), at the door angles `theta_deg`; the front's plane (4,)."""
    n0 = np.array([-np.sin(yaw), np.cos(yaw)])
    u = np.array([np.cos(yaw), np.sin(yaw)])  # along the front, away from the hinge
    th = np.radians(np.asarray(theta_deg, float))
    rot = np.stack([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]]).transpose(2, 0, 1)
    arm = r_door * u + standoff * n0
    pts = np.asarray(hinge) + rot @ arm
    return np.column_stack([pts, np.full(len(th), z)]), np.array([*n0, 0.0, n0 @ np.asarray(hinge)])


def test_the_door_pull_turns_about_a_hinge_in_the_fronts_plane():
    from sim2d3d.skills.pull import PullParams, front_pull_path

    pts, plane = _door([0, 20, 40, 60, 75])
    path, facing, kind = front_pull_path(pts, pts[0], plane, PullParams())
    assert kind == "arc"
    np.testing.assert_allclose(path[0], pts[0], atol=1e-9)
    np.testing.assert_allclose(path[-1], pts[-1], atol=1e-6)  # exact points: the hinge is recovered
    hinge = np.array([0.35, -0.3])
    np.testing.assert_allclose(np.hypot(*(path[:, :2] - hinge).T), np.hypot(*(pts[0, :2] - hinge)), atol=1e-6)
    np.testing.assert_allclose(facing[0, :2], plane[:2], atol=1e-9)  # grasped facing the front
    yaw_end = np.arctan2(facing[-1, 1], facing[-1, 0]) - np.arctan2(plane[1], plane[0])
    assert np.degrees(np.angle(np.exp(1j * yaw_end))) == pytest.approx(75, abs=1e-6)  # the facing turns with the door


def test_a_noisy_door_trace_still_starts_along_the_fronts_normal():
    """Trace points off the arc by 2-3 cm: the free circle fit (pull_path) puts the hinge ~9 cm off and
    turns the approach away from the front's normal; on the front the approach is the normal and the
    hinge lands within 1.5 cm of the true one."""
    from sim2d3d.skills.pull import PullParams, fit_circle_xy, front_pull_path, pull_path

    pts, plane = _door([0, 20, 40, 60, 75])
    hinge = np.array([0.35, -0.3])
    for noise in ([[0.025, -0.02], [-0.03, 0.01], [0.02, 0.025], [-0.015, -0.02]],
                  [[0.02, 0.02], [0.02, -0.025], [-0.025, 0.02], [0.02, 0.01]]):
        noisy = pts + np.vstack([[0, 0, 0], np.column_stack([noise, np.zeros(4)])])
        free_path, free, _ = pull_path(noisy, PullParams())
        path, facing, kind = front_pull_path(noisy, pts[0], plane, PullParams())
        assert kind == "arc" and np.degrees(np.arccos(free[0, :2] @ plane[:2])) > 5
        assert np.linalg.norm(fit_circle_xy(free_path[:, :2])[0] - hinge) > 0.05
        np.testing.assert_allclose(facing[0, :2], plane[:2], atol=1e-9)
        assert np.linalg.norm(fit_circle_xy(path[:, :2])[0] - hinge) < 0.015


def test_a_drawer_pull_runs_along_the_fronts_normal_as_far_as_the_trace_goes():
    from sim2d3d.skills.pull import PullParams, front_pull_path

    n = np.array([0.3, 0.95, 0.0]) / np.hypot(0.3, 0.95)
    bar = np.array([0.5, -0.2, 0.1])
    skew = np.array([n[1], -n[0], 0.0])
    pts = np.vstack([bar + 0.01 * skew, bar + 0.12 * n + 0.02 * skew])  # a straight trace, skewed and offset
    path, facing, kind = front_pull_path(pts, bar, np.array([*n, n @ bar - 0.04]), PullParams())
    assert kind == "line"
    np.testing.assert_allclose(path, [bar, bar + 0.12 * n], atol=1e-12)
    np.testing.assert_allclose(facing, [n, n], atol=1e-12)
    assert front_pull_path(pts, bar, np.array([0.0, 0.6, 0.8, 0.0]), PullParams()) is None  # not an upright front
    _, _, kind = front_pull_path(pts[::-1], bar + 0.12 * n, np.array([*n, 0.0]), PullParams())
    assert kind == "none"  # the trace ends behind the bar: nothing to pull


def test_the_refined_grasp_centres_on_the_top_face_not_the_upper_side_wall():
    """A block's top face (centre (0.45, 0.1), 5 cm high) and the upper part of its side wall facing
    the camera (+x), 3.85-4.35 cm high: the literal top face (above 75 % of the height) takes the wall
    in and grasps towards the camera; refined (above 90 %) grasps the top face's centre."""
    from skill_lifts import ROBOT, synthetic_lift

    lift = synthetic_lift((0.45, 0.1), 0.05, (0.02, 0.02), [[0.45, 0.1, 0.03], [0.45, -0.1, 0.03]])
    top = lift.box_points_world[lift.box_points_world[:, 2] == 0.05]
    zs, ys = np.meshgrid(np.arange(0.0385, 0.0445, 0.0015), np.arange(-0.02, 0.0201, 0.003))
    wall = np.column_stack([np.full(zs.size, 0.47), 0.1 + ys.ravel(), zs.ravel()])
    lift = lift._replace(box_points_world=np.vstack([lift.box_points_world, wall]), flags=("refined_box",))
    skill = get_skill("pick_place")
    literal, refined = skill.plan(lift, {}, ROBOT), skill.plan(lift, {}, ROBOT, assist="refined")
    assert literal.plan[1].position[0] > 0.45 + 0.002  # pulled towards the wall
    np.testing.assert_allclose(refined.plan[1].position[:2], top[:, :2].mean(axis=0), atol=1e-6)
