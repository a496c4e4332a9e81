"""estimate_object_in_box against synthetic depth points of known boxes (sim2d3d/lift/object_estimate.py)."""

import numpy as np

from sim2d3d.lift.depth import LiftResult
from sim2d3d.lift.object_estimate import estimate_object_in_box


def _grid(centre, half, yaw, z, step=0.002):
    """Points on a yawed rectangle (half sizes `half`) at height z, like depth pixels on a face."""
    u = np.arange(-half[0] + step / 2, half[0], step)
    v = np.arange(-half[1] + step / 2, half[1], step)
    gu, gv = (g.ravel() for g in np.meshgrid(u, v))
    c, s = np.cos(yaw), np.sin(yaw)
    return np.column_stack([centre[0] + c * gu - s * gv, centre[1] + s * gu + c * gv, np.full(gu.size, z)])


def _lift(points, support_z):
    return LiftResult(np.array([0.0, 0, 10, 10]), np.vstack(points), support_z, None,
                      np.zeros((0, 3)), np.zeros(3), np.zeros((0, 3)), ())


def test_a_yawed_block_gives_its_centre_height_and_axes():
    centre, half, yaw, h, table = np.array([0.45, -0.12]), (0.03, 0.012), 0.4, 0.04, 0.01
    top = _grid(centre, half, yaw, table + h)
    side = np.column_stack([top[:40, :2], np.linspace(table + 0.006, table + h - 0.012, 40)])  # a side face
    floor = _grid(centre + 0.05, (0.02, 0.02), 0.0, table)  # table seen in the box
    obj = estimate_object_in_box(_lift([top, side, floor], table))
    assert obj.found and obj.flags == () and obj.from_top_face
    assert np.allclose(obj.centre_xy, centre, atol=1e-4)
    assert abs(obj.height - h) < 1e-9 and abs(obj.top_z - (table + h)) < 1e-9 and obj.support_z == table
    assert obj.n_points == len(top) + len(side)
    major = obj.axes_xy[:, 1]
    assert abs(abs(major @ [np.cos(yaw), np.sin(yaw)]) - 1) < 1e-6  # the long side
    # n grid points `step` apart along a side: variance (n^2 - 1) step^2 / 12 (-> a^2 / 12), the
    # covariance being the unbiased one (N / (N - 1)) over the N top-face points
    n_long, n_short, N = round(2 * half[0] / 0.002), round(2 * half[1] / 0.002), len(top)
    var = np.array([n_short**2 - 1, n_long**2 - 1]) * 0.002**2 / 12 * N / (N - 1)
    assert np.allclose(obj.axes_var, var, rtol=1e-6)


def test_the_support_falls_back_and_an_empty_box_is_flagged():
    top = _grid((0.5, 0.0), (0.02, 0.02), 0.0, 0.03)
    obj = estimate_object_in_box(_lift([top], np.nan), fallback_support_z=0.0)
    assert obj.found and obj.flags == ("support_unknown",) and abs(obj.height - 0.03) < 1e-12
    flat = estimate_object_in_box(_lift([_grid((0.5, 0.0), (0.02, 0.02), 0.0, 0.0)], 0.0))
    assert not flat.found and flat.flags == ("no_object_in_box",) and flat.n_points == 0
    assert np.isnan(flat.centre_xy).all() and flat.support_z == 0.0
    few = estimate_object_in_box(_lift([top[:4]], 0.0))  # below min_points
    assert not few.found and few.n_points == 4


def test_a_thin_cap_over_a_panel_is_found_by_its_top_band():
    panel = _grid((0.5, 0.0), (0.04, 0.02), 0.0, 0.03)
    cap_xy = np.array([0.515, 0.004])
    cap = _grid(cap_xy, (0.006, 0.006), 0.0, 0.046)
    lift = _lift([panel, cap], 0.0)
    assert 0.02 < len(cap) / (len(cap) + len(panel)) < 0.05  # seen by a 98th, missed by a 95th percentile
    band = estimate_object_in_box(lift, min_height_m=None, top_percentile=98, top_band_m=0.0015, min_top_points=1)
    assert band.found and np.allclose(band.centre_xy, cap_xy, atol=1e-9) and abs(band.top_z - 0.046) < 1e-12
    frac = estimate_object_in_box(lift)  # the block defaults: the panel is the object
    assert abs(frac.top_z - 0.03) < 1e-12 and np.linalg.norm(frac.centre_xy - cap_xy) > 0.01
    low = estimate_object_in_box(_lift([panel], 0.0), min_height_m=None, min_top_height_m=0.05)
    assert not low.found and "no_object_in_box" in low.flags


def test_stray_points_behind_the_object_leave_its_top_face_with_top_cluster_m():
    centre, table, h = np.array([0.43, 0.18]), 0.0, 0.07
    top = _grid(centre, (0.014, 0.014), 0.0, table + h)
    rng = np.random.default_rng(3)  # a few points of something behind, 10-20 cm off, at the top's height
    stray = np.column_stack([centre + rng.uniform(0.10, 0.20, (6, 2)) * [1, -1], np.full(6, table + h - 0.003)])
    lift = _lift([top, stray], table)
    plain = estimate_object_in_box(lift)
    patch = estimate_object_in_box(lift, top_cluster_m=0.03)
    assert np.linalg.norm(plain.centre_xy - centre) > 0.005  # the mean follows the strays
    assert np.allclose(patch.centre_xy, centre, atol=1e-9) and len(patch.footprint_xy) == len(top)
    assert patch.n_points == plain.n_points and patch.top_z == plain.top_z  # only the top face changes


def test_a_taller_thing_in_the_boxs_edge_leaves_the_object_with_object_cluster_m():
    """An apple-sized object fills the box; the top of a taller can in front reaches into its edge
    (seed 9304 of put_apple_in_bowl_and_orange_on_plate): the highest points are the can's."""
    centre, table = np.array([0.517, -0.203]), 0.0
    apple = np.vstack([_grid(centre, (0.03, 0.03), 0.0, z) for z in (0.03, 0.05, 0.07)])  # faces up to 7 cm
    can_xy = centre + [0.148, 0.072]  # 16 cm nearer the camera
    can_top = _grid(can_xy + [-0.02, 0], (0.01, 0.02), 0.0, 0.12)  # the part of its top inside the box
    lift = _lift([apple, can_top], table)
    plain = estimate_object_in_box(lift, top_cluster_m=0.03)
    assert np.linalg.norm(plain.centre_xy - can_xy) < 0.03 and abs(plain.top_z - 0.12) < 1e-9  # the can's top won
    obj = estimate_object_in_box(lift, top_cluster_m=0.03, object_cluster_m=0.03)
    assert np.allclose(obj.centre_xy, centre, atol=1e-3) and abs(obj.top_z - 0.07) < 1e-9
    assert obj.n_points == len(apple)
    # one object alone: the option changes nothing
    alone = _lift([apple], table)
    a, b = estimate_object_in_box(alone, top_cluster_m=0.03), estimate_object_in_box(alone, top_cluster_m=0.03,
                                                                                       object_cluster_m=0.03)
    assert np.array_equal(a.centre_xy, b.centre_xy) and a.top_z == b.top_z and a.n_points == b.n_points


def test_largest_patch_is_single_linkage_against_brute_force():
    from scipy.cluster.hierarchy import fcluster, linkage

    from sim2d3d.lift.object_estimate import largest_patch

    rng = np.random.default_rng(7)
    for _ in range(20):
        xy = np.vstack([rng.normal(c, 0.01, (rng.integers(3, 30), 2)) for c in rng.uniform(-0.1, 0.1, (3, 2))])
        link = float(rng.uniform(0.005, 0.03))
        labels = fcluster(linkage(xy, "single"), t=link, criterion="distance")  # merged below `link`
        sizes = np.bincount(labels)
        mask = largest_patch(xy, link)
        assert mask.sum() == sizes.max()
        assert len(set(labels[mask])) == 1
    assert largest_patch(np.zeros((1, 2)), 0.01).tolist() == [True]
