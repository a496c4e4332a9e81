"""sim2d3d.camera: intrinsics, poses, project / unproject, checked against OpenCV, dm_control and
actual renders (half-pixel convention included)."""

from __future__ import annotations

import numpy as np
import pytest

import sim2d3d  # noqa: F401  - chooses MUJOCO_GL before mujoco / dm_control are imported
from sim2d3d import camera as cam
from sim2d3d.render import gl

import cv2  # noqa: E402
import mujoco  # noqa: E402

W, H = 640, 480
FLOOR = 0.6  # half size of the floor plane [m]


def _random_pose(rng) -> np.ndarray:
    pos = rng.uniform(-1, 1, 3) + [0, 0, 1.5]
    target = rng.uniform(-0.3, 0.3, 3)
    return cam.T_world_cam_look_at(pos, target)


def _scene_xml(n_spheres: int = 0, seed: int = 0) -> tuple[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    centres = []
    while len(centres) < n_spheres:  # well separated, inside the floor
        c = np.array([*rng.uniform(-0.4, 0.4, 2), rng.uniform(0.03, 0.3)])
        if all(np.linalg.norm(c - o) > 0.12 for o in centres):
            centres.append(c)
    spheres = "\n".join(
        f'<geom name="s{i}" type="sphere" size=".02" pos="{c[0]} {c[1]} {c[2]}" rgba="1 1 0 1"/>'
        for i, c in enumerate(centres)
    )
    xyaxes = " ".join(f"{v:.12g}" for v in cam.look_at([1.3, 0.4, 1.0], [0, 0, 0.1]))
    quat = " ".join(f"{v:.12g}" for v in cam.look_at_quat([-1.0, -0.8, 1.4], [0.05, 0, 0]))
    # a camera on a rotated body: look_at works in the parent (body) frame
    a = np.deg2rad(30)
    R_world_body = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    body_pos = np.array([0.2, 0.0, 0.5])
    target_body = R_world_body.T @ (np.array([0.0, 0.0, 0.0]) - body_pos)
    body_xy = " ".join(f"{v:.12g}" for v in cam.look_at([0.3, 0.9, 0.6], target_body,
                                                          up=R_world_body.T @ [0, 0, 1]))
    xml = f"""
    <mujoco>
      <worldbody>
        <light pos="0 0 3" dir="0 0 -1"/>
        <geom name="floor" type="plane" size="{FLOOR} {FLOOR} .05" rgba=".5 .5 .5 1"/>
        {spheres}
        <camera name="oblique" pos="1.3 0.4 1.0" xyaxes="{xyaxes}" fovy="50"/>
        <camera name="quat" pos="-1.0 -0.8 1.4" quat="{quat}"/>
        <body pos="0.2 0 0.5" euler="0 0 30">
          <camera name="body_cam" pos="0.3 0.9 0.6" xyaxes="{body_xy}" fovy="60"/>
        </body>
      </worldbody>
    </mujoco>"""
    return xml, np.array(centres).reshape(-1, 3)


@pytest.fixture(scope="module")
def renderer():
    from sim2d3d.render import get_gl_context

    try:
        get_gl_context()
    except gl.GLBackendError as exc:  # pragma: no cover
        pytest.skip(f"no headless GL: {exc}")
    from sim2d3d.render import SceneRenderer

    xml, centres = _scene_xml(12, seed=3)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    r = SceneRenderer(model, W, H)
    yield model, data, r, centres
    r.close()


# ------------------------------------------------------------------------------------- pure maths


def test_intrinsics():
    K = cam.intrinsics(45.0, W, H)
    f = 0.5 * H / np.tan(np.deg2rad(22.5))
    np.testing.assert_allclose(K, [[f, 0, W / 2], [0, f, H / 2], [0, 0, 1]])
    assert cam.fovy_from_intrinsics(K, H) == pytest.approx(45.0)
    with pytest.raises(ValueError):
        cam.intrinsics(0, W, H)


def test_project_unproject_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(20):
        T = _random_pose(rng)
        K = cam.intrinsics(rng.uniform(30, 90), W, H)
        p_cam = np.column_stack([rng.uniform(-1, 1, (200, 2)), rng.uniform(0.1, 5, 200)])
        p_world = p_cam @ T[:3, :3].T + T[:3, 3]
        uv, depth = cam.project(p_world, K, T)
        np.testing.assert_allclose(depth, p_cam[:, 2], atol=1e-12)
        back = cam.unproject(uv, depth, K, T)
        np.testing.assert_allclose(back, p_world, atol=1e-9)
        origin, dirs = cam.pixel_rays(uv, K, T)
        np.testing.assert_allclose(np.linalg.norm(dirs, axis=1), 1.0)
        # the world point lies on its pixel's ray
        along = (p_world - origin) @ dirs.T
        closest = origin + np.diag(along)[:, None] * dirs
        np.testing.assert_allclose(closest, p_world, atol=1e-9)


def test_behind_camera_and_invalid_depth():
    T = np.eye(4)
    K = cam.intrinsics(60, W, H)
    uv, depth = cam.project(np.array([[0, 0, 1.0], [0, 0, -1.0], [0.1, 0, 0.0]]), K, T)
    np.testing.assert_allclose(uv[0], [W / 2, H / 2])
    assert np.isnan(uv[1:]).all()
    np.testing.assert_allclose(depth, [1, -1, 0])
    pts = cam.unproject(np.full((4, 2), 100.0), [1.0, np.inf, -1.0, np.nan], K, T)
    assert np.isfinite(pts[0]).all() and np.isnan(pts[1:]).all()
    # a single point (3,) is accepted as (1, 3)
    assert cam.project(np.array([0, 0, 2.0]), K, T)[0].shape == (1, 2)


def test_intersect_plane_z():
    origin = np.array([0.0, 0.0, 1.0])
    dirs = np.array([[0, 0, -1.0], [1, 0, 0], [0, 0, 1], [0.6, 0, -0.8]])
    hit = cam.intersect_plane_z(origin, dirs, 0.0)
    np.testing.assert_allclose(hit[0], [0, 0, 0])
    assert np.isnan(hit[1]).all() and np.isnan(hit[2]).all()  # parallel / behind
    np.testing.assert_allclose(hit[3], [0.75, 0, 0])


def test_matches_cv2_project_points():
    rng = np.random.default_rng(1)
    for _ in range(10):
        T = _random_pose(rng)
        K = cam.intrinsics(rng.uniform(30, 90), W, H)
        T_cam_world = cam.invert_transform(T)
        np.testing.assert_allclose(T_cam_world @ T, np.eye(4), atol=1e-12)
        rvec, _ = cv2.Rodrigues(T_cam_world[:3, :3])
        tvec = T_cam_world[:3, 3]
        p_world = rng.uniform(-0.5, 0.5, (100, 3))
        expected, _ = cv2.projectPoints(p_world, rvec, tvec, K, np.zeros(5))
        uv, depth = cam.project(p_world, K, T)
        assert (depth > 0).all()
        np.testing.assert_allclose(uv, expected.reshape(-1, 2), atol=1e-6)


def test_look_at_and_quat():
    rng = np.random.default_rng(2)
    for _ in range(20):
        pos, target = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
        xy = cam.look_at(pos, target)
        q = cam.look_at_quat(pos, target)
        x, y = xy[:3], xy[3:]
        z = np.cross(x, y)
        R_mj = np.column_stack([x, y, z])  # MuJoCo camera axes in the world
        np.testing.assert_allclose(R_mj.T @ R_mj, np.eye(3), atol=1e-12)
        fwd = (target - pos) / np.linalg.norm(target - pos)
        np.testing.assert_allclose(-z, fwd, atol=1e-12)  # MuJoCo cameras look along -z
        assert abs(x[2]) < 1e-12  # no roll: x stays horizontal
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, q)
        np.testing.assert_allclose(mat.reshape(3, 3), R_mj, atol=1e-12)
        q_ref = np.zeros(4)
        mujoco.mju_mat2Quat(q_ref, R_mj.ravel())
        assert min(np.abs(q - q_ref).max(), np.abs(q + q_ref).max()) < 1e-9
        T = cam.T_world_cam_look_at(pos, target)
        np.testing.assert_allclose(T, cam.T_world_cam_from_mujoco(pos, R_mj), atol=1e-12)
    with pytest.raises(ValueError):
        cam.look_at([0, 0, 1], [0, 0, 0])  # parallel to up


# -------------------------------------------------------------------------------- against MuJoCo


@pytest.mark.parametrize("name", ["oblique", "quat", "body_cam"])
def test_pose_from_mujoco_and_dm_control_matrix(name):
    """Same projection as dm_control's Camera.matrix, up to its half-pixel convention."""
    from dm_control import mujoco as dm_mujoco

    xml, _ = _scene_xml(0)
    physics = dm_mujoco.Physics.from_xml_string(xml)
    model, data = physics.model._model, physics.data._data
    T = cam.camera_pose(model, data, name)
    np.testing.assert_allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-9)
    np.testing.assert_allclose(T[:3, 3], data.cam_xpos[model.camera(name).id])
    # OpenCV axes: z forward = MuJoCo -z, y down = MuJoCo -y
    xmat = data.cam_xmat[model.camera(name).id].reshape(3, 3)
    np.testing.assert_allclose(T[:3, 2], -xmat[:, 2])
    np.testing.assert_allclose(T[:3, 1], -xmat[:, 1])
    K = cam.camera_intrinsics(model, name, W, H)
    P = dm_mujoco.Camera(physics, height=H, width=W, camera_id=name).matrix
    p_world = np.random.default_rng(4).uniform(-0.5, 0.5, (50, 3))
    x = np.column_stack([p_world, np.ones(50)]) @ P.T
    uv_dm = x[:, :2] / x[:, 2:]
    uv, depth = cam.project(p_world, K, T)
    assert (depth > 0).all()
    # dm_control puts pixel centres at integers ((W-1)/2 principal point); we at j + 0.5
    np.testing.assert_allclose(uv - 0.5, uv_dm, atol=1e-6)


def test_authored_cameras_look_at_their_targets():
    xml, _ = _scene_xml(0)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    for name, target in (("oblique", [0, 0, 0.1]), ("quat", [0.05, 0, 0]), ("body_cam", [0, 0, 0])):
        K = cam.camera_intrinsics(model, name, W, H)
        uv, _ = cam.project(np.array([target], float), K, cam.camera_pose(model, data, name))
        np.testing.assert_allclose(uv[0], [W / 2, H / 2], atol=1e-5)


def test_sphere_centres_fall_on_their_segments(renderer):
    model, data, r, centres = renderer
    for name in ("oblique", "quat", "body_cam"):
        seg = r.segmentation(data, name)
        K, T = r.intrinsics(name), r.camera_pose(data, name)
        uv, depth = cam.project(centres, K, T)
        inside = (depth > 0) & (uv[:, 0] >= 0) & (uv[:, 0] < W) & (uv[:, 1] >= 0) & (uv[:, 1] < H)
        assert inside.sum() >= 8, name
        origin = T[:3, 3]
        for i in np.flatnonzero(inside):
            ray = (centres[i] - origin) / np.linalg.norm(centres[i] - origin)
            t = (centres - origin) @ ray
            miss = np.linalg.norm(centres - origin - t[:, None] * ray, axis=1)
            if np.any((miss < 0.02) & (t < t[i]) & (np.arange(len(t)) != i)):
                continue  # its centre is hidden behind another sphere
            row, col = int(uv[i, 1]), int(uv[i, 0])
            gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"s{i}")
            assert seg[row, col] == gid, (name, i)
            # blob centroid ~ projected centre (small spheres: perspective bias << 0.5 px),
            # checked for blobs that no other sphere can overlap and that are not cut by the border
            rows, cols = np.nonzero(seg == gid)
            r_px = K[1, 1] * 0.02 / depth
            others = np.delete(np.arange(len(uv)), i)
            gap = np.linalg.norm(uv[others] - uv[i], axis=1) - r_px[others] - r_px[i]
            if len(rows) > 30 and rows.min() > 0 and cols.min() > 0 and rows.max() < H - 1 \
                    and cols.max() < W - 1 and not (gap < 3).any():
                centroid = np.array([cols.mean() + 0.5, rows.mean() + 0.5])
                assert np.abs(centroid - uv[i]).max() < 0.25, (name, i, centroid - uv[i])


@pytest.mark.parametrize("camera", ["oblique", "quat", "body_cam",
                                    cam.FreeCamera((0.9, -1.1, 0.8), (0.0, 0.1, 0.0))])
def test_floor_edges_half_pixel_exact(renderer, camera):
    """Predict which pixel centres see the floor from K / T alone; rasterisation covers exactly
    the pixels whose centre lies inside. A half-pixel slip would mismatch whole edge rows."""
    model, data, r, _ = renderer
    seg = r.render_all(data, camera, rgb=False, depth=False, seg_hide_groups=()).seg
    floor_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    K, T = r.intrinsics(camera), r.camera_pose(data, camera)

    def floor_at(offset):
        origin, dirs = cam.pixel_rays(cam.pixel_grid(W, H) + offset, K, T)
        hit = cam.intersect_plane_z(origin, dirs, 0.0)
        with np.errstate(invalid="ignore"):
            return (np.abs(hit[:, :2]) <= FLOOR).all(axis=1).reshape(H, W)

    centre = floor_at(0.0)
    shifted = [floor_at(np.array(o)) for o in ((0.2, 0), (-0.2, 0), (0, 0.2), (0, -0.2))]
    robust = np.all([s == centre for s in shifted], axis=0)  # not within 0.2 px of an edge
    seen = (seg == floor_id) | (seg >= 0) & (seg != floor_id) & centre  # spheres occlude floor
    assert (~robust).sum() > 100  # the floor's edge is in view
    assert np.array_equal(seen[robust], centre[robust])


def test_depth_unprojects_floor_onto_z0(renderer):
    model, data, r, _ = renderer
    floor_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor")
    for name in ("oblique", "quat", "body_cam"):
        out = r.render_all(data, name, rgb=False, seg_hide_groups=(2, 3))
        mask = (out.seg == floor_id).ravel()
        assert mask.sum() > 10000
        pts = cam.unproject(cam.pixel_grid(W, H)[mask], out.depth.ravel()[mask],
                            r.intrinsics(name), r.camera_pose(data, name))
        assert np.abs(pts[:, 2]).max() < 1e-3, (name, np.abs(pts[:, 2]).max())
        assert (np.abs(pts[:, :2]) <= FLOOR + 1e-3).all()
        bg = out.seg == -1
        assert np.isinf(out.depth[bg]).all()
        assert np.isnan(cam.unproject(cam.pixel_grid(W, H)[bg.ravel()][:5],
                                      out.depth[bg][:5], r.intrinsics(name),
                                      r.camera_pose(data, name))).all() or not bg.any()


def test_camera_id_and_errors():
    xml, _ = _scene_xml(0)
    model = mujoco.MjModel.from_xml_string(xml)
    assert cam.camera_id(model, "quat") == 1 and cam.camera_id(model, 2) == 2
    with pytest.raises(ValueError):
        cam.camera_id(model, "missing")
    with pytest.raises(ValueError):
        cam.camera_id(model, 7)
    assert cam.camera_fovy(model, "oblique") == pytest.approx(50.0)
    assert cam.camera_fovy(model, -1) == pytest.approx(model.vis.global_.fovy)
    with pytest.raises(ValueError):
        cam.free_camera_params([0, 0, 1], [0, 0, 0])  # straight down: no roll reference
