"""sim2d3d.render: GL backend selection, shared GL context, RGB / depth / segmentation."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import sim2d3d  # noqa: F401  - chooses MUJOCO_GL before mujoco is imported
from sim2d3d import camera as cam
from sim2d3d.render import gl

import mujoco  # noqa: E402  (after sim2d3d on purpose)

W, H = 640, 480

SCENE = """
<mujoco model="render_test">
  <visual><global offwidth="320" offheight="240"/></visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1=".3 .5 .7" rgb2="0 0 0"
             width="64" height="384"/>
    <texture name="grid" type="2d" builtin="checker" width="64" height="64"
             rgb1=".4 .4 .4" rgb2=".6 .6 .6"/>
    <material name="grid" texture="grid" texrepeat="4 4"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="1 1 0.05" material="grid"/>
    <geom name="red" type="box" size=".08 .08 .08" pos="0 0 .08" rgba="1 0 0 1" group="0"/>
    <geom name="blue" type="box" size=".08 .08 .08" pos="0 .35 .08" rgba="0 0 1 1" group="2"/>
    <camera name="cam" pos="1.6 0 1.1" xyaxes="0 1 0 -0.55 0 1"/>
  </worldbody>
</mujoco>
"""

OTHER = """
<mujoco><worldbody>
  <geom name="ball" type="sphere" size=".1" pos="0 0 .1" rgba="0 1 0 1"/>
  <camera name="c" pos="1 0 .5" xyaxes="0 1 0 -.4 0 1"/>
</worldbody></mujoco>
"""


def _gl_or_skip():
    from sim2d3d.render import get_gl_context

    try:
        return get_gl_context()
    except gl.GLBackendError as exc:  # pragma: no cover - machines without EGL / OSMesa
        pytest.skip(f"no headless GL: {exc}")


@pytest.fixture(scope="module")
def scene():
    _gl_or_skip()
    from sim2d3d.render import SceneRenderer

    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    r = SceneRenderer(model, W, H)
    yield model, data, r
    r.close()


def _gid(model, name):
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)


def _px(model, data, point, camera="cam"):
    K = cam.camera_intrinsics(model, camera, W, H)
    T = cam.camera_pose(model, data, camera)
    uv, z = cam.project(np.asarray(point, float)[None], K, T)
    assert z[0] > 0
    return uv[0], K, T


def _rc(uv):
    return int(np.floor(uv[1])), int(np.floor(uv[0]))  # (row, col) of the pixel containing uv


# -------------------------------------------------------------------------------------- GL backend


def test_backend_chosen_before_mujoco_import():
    code = (
        "import os, sys; os.environ.pop('MUJOCO_GL', None); os.environ.pop('PYOPENGL_PLATFORM', None)\n"
        "import sim2d3d\n"
        "from sim2d3d.render import gl\n"
        "print('mujoco' in sys.modules, os.environ.get('MUJOCO_GL'), gl.selected_backend())\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    imported, env_gl, chosen = out.stdout.split()
    assert imported == "False"  # import sim2d3d does not import mujoco
    assert env_gl == chosen


@pytest.mark.parametrize("value", ["osmesa", "egl", "glfw"])
def test_select_respects_user_mujoco_gl(value):
    code = (
        "import os, sys, sim2d3d\n"
        "from sim2d3d.render import gl\n"
        "i = gl.backend_info()\n"
        "print(os.environ['MUJOCO_GL'], os.environ.get('PYOPENGL_PLATFORM', '-'), i.backend, i.source)\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "PYOPENGL_PLATFORM"}
    env["MUJOCO_GL"] = value
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    mujoco_gl, pyopengl, backend, source = out.stdout.split()
    assert (mujoco_gl, backend, source) == (value, value, "user")
    assert pyopengl == (value if value in ("egl", "osmesa") else "-")


@pytest.fixture
def fresh_gl(monkeypatch):
    """select_gl_backend with no user setting and restorable module state."""
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    monkeypatch.delenv("PYOPENGL_PLATFORM", raising=False)
    monkeypatch.setattr(gl, "_INFO", None)
    monkeypatch.setattr(gl, "_ERROR", None)
    monkeypatch.setattr(gl, "_pyopengl_available", lambda: True)
    return monkeypatch


def test_select_error_names_packages_when_probes_fail(fresh_gl):
    fresh_gl.setitem(gl._PROBES, "egl", lambda: (False, "no EGL device"))
    fresh_gl.setitem(gl._PROBES, "osmesa", lambda: (False, "libOSMesa.so.8 not found"))
    with pytest.raises(gl.GLBackendError) as err:
        gl.select_gl_backend(force=True)
    msg = str(err.value)
    for needle in ("libegl1", "libgl1-mesa-dri", "libegl-mesa0", "libosmesa6", "apt-get",
                   "MUJOCO_GL", "no EGL device", "libOSMesa.so.8 not found"):
        assert needle in msg
    assert gl.selected_backend() is None
    with pytest.raises(gl.GLBackendError):  # cached
        gl.select_gl_backend()
    assert "MUJOCO_GL" not in os.environ


@pytest.mark.filterwarnings("ignore:mujoco was imported before")
def test_select_falls_back_to_osmesa(fresh_gl):
    fresh_gl.setitem(gl._PROBES, "egl", lambda: (False, "no EGL device"))
    fresh_gl.setitem(gl._PROBES, "osmesa", lambda: (True, "OSMesa (fake)"))
    assert gl.select_gl_backend(force=True) == "osmesa"
    assert os.environ["MUJOCO_GL"] == "osmesa" and os.environ["PYOPENGL_PLATFORM"] == "osmesa"
    assert gl.backend_info() == gl.GLBackendInfo("osmesa", "probed", "OSMesa (fake)")


@pytest.mark.filterwarnings("ignore:mujoco was imported before")
def test_select_prefers_egl(fresh_gl):
    fresh_gl.setitem(gl._PROBES, "egl", lambda: (True, "EGL (fake)"))
    fresh_gl.setitem(gl._PROBES, "osmesa", lambda: pytest.fail("osmesa probed although EGL works"))
    assert gl.select_gl_backend(force=True) == "egl"
    assert os.environ["MUJOCO_GL"] == "egl" and os.environ["PYOPENGL_PLATFORM"] == "egl"


def test_no_backend_import_warns_and_renderer_raises():
    """End to end in a subprocess: only OSMesa allowed (PYOPENGL_PLATFORM=osmesa) and missing."""
    if gl._probe_osmesa()[0]:
        pytest.skip("OSMesa is installed here")
    code = (
        "import warnings, sys\n"
        "with warnings.catch_warnings(record=True) as w:\n"
        "    warnings.simplefilter('always')\n"
        "    import sim2d3d\n"
        "assert any('libosmesa6' in str(x.message) for x in w), [str(x.message) for x in w]\n"
        "import mujoco\n"
        "from sim2d3d.render import SceneRenderer, GLBackendError\n"
        "m = mujoco.MjModel.from_xml_string('<mujoco/>')\n"
        "try:\n"
        "    SceneRenderer(m)\n"
        "except GLBackendError as e:\n"
        "    print('raised', 'libegl1' in str(e))\n"
    )
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    env["PYOPENGL_PLATFORM"] = "osmesa"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["raised", "True"]


def test_real_probes_do_not_raise():
    for probe in (gl._probe_egl, gl._probe_osmesa):
        ok, detail = probe()
        assert isinstance(ok, bool) and isinstance(detail, str) and detail


# ------------------------------------------------------------------------------------------- images


def test_rgb_shows_red_box(scene):
    model, data, r = scene
    img = r.rgb(data, "cam")
    assert img.shape == (H, W, 3) and img.dtype == np.uint8
    uv, _, _ = _px(model, data, [0, 0, 0.16])  # centre of the red box's top face
    row, col = _rc(uv)
    red = img[row, col].astype(int)
    assert red[0] > 150 and red[1] < 60 and red[2] < 60, red
    # top row first: the box is below the image centre (camera looks down at it) ...
    assert row > H / 2
    # ... and the far part of the image (top) is sky / far floor, not red
    assert not np.any((img[:20, :, 0] > 150) & (img[:20, :, 1] < 60))
    # the same camera by id
    assert np.array_equal(r.rgb(data, model.camera("cam").id), img)


def test_depth_on_floor_matches_ray_plane_intersection(scene):
    model, data, r = scene
    depth = r.depth(data, "cam")
    seg = r.segmentation(data, "cam")
    assert depth.shape == (H, W) and depth.dtype == np.float32
    K = r.intrinsics("cam")
    T = r.camera_pose(data, "cam")
    floor = np.argwhere(seg == _gid(model, "floor"))
    rng = np.random.default_rng(0)
    rows_cols = floor[rng.choice(len(floor), 500, replace=False)]
    uv = rows_cols[:, ::-1] + 0.5
    origin, dirs = cam.pixel_rays(uv, K, T)
    hit = cam.intersect_plane_z(origin, dirs, 0.0)
    z_analytic = (hit - T[:3, 3]) @ T[:3, 2]  # camera-frame z of the intersection
    z = depth[rows_cols[:, 0], rows_cols[:, 1]]
    rel = np.abs(z - z_analytic) / z_analytic
    assert rel.max() < 1e-3, rel.max()


def test_depth_background_is_inf_and_sky_is_unlabelled(scene):
    model, data, r = scene
    out = r.render_all(data, "cam")
    assert np.isinf(out.depth[0]).all() and (out.depth[0] > 0).all()  # beyond the floor's edge
    assert (out.seg[0] == -1).all()
    assert np.isfinite(out.depth[H - 1]).all()


def test_depth_hides_robot_groups(scene):
    model, data, r = scene
    uv, K, T = _px(model, data, [0, 0.35, 0.16])  # top of the blue (group 2) box
    row, col = _rc(uv)
    with_blue = r.depth(data, "cam", hide_groups=())
    without = r.depth(data, "cam")  # default hides groups 2 and 3
    # visible: about the distance to the box top; hidden: the floor behind it (farther)
    z_top = (np.array([0, 0.35, 0.16]) - T[:3, 3]) @ T[:3, 2]
    assert abs(with_blue[row, col] - z_top) < 0.01
    origin, d = cam.pixel_rays(np.array([[col + 0.5, row + 0.5]]), K, T)
    z_floor = (cam.intersect_plane_z(origin, d, 0.0)[0] - T[:3, 3]) @ T[:3, 2]
    assert abs(without[row, col] - z_floor) < 1e-3 * z_floor
    seg_all = r.segmentation(data, "cam")
    seg_hidden = r.segmentation(data, "cam", hide_groups=(2,))
    assert seg_all[row, col] == _gid(model, "blue")
    assert seg_hidden[row, col] == _gid(model, "floor")
    rgb = r.rgb(data, "cam")
    assert rgb[row, col, 2] > 150 and rgb[row, col, 0] < 60


def test_segmentation_ids(scene):
    model, data, r = scene
    seg = r.segmentation(data, "cam")
    assert seg.shape == (H, W) and seg.dtype == np.int32
    assert set(np.unique(seg)) == {-1, _gid(model, "floor"), _gid(model, "red"), _gid(model, "blue")}
    for name, point in (("red", [0, 0, 0.16]), ("blue", [0, 0.35, 0.16]), ("floor", [0.5, -0.5, 0])):
        uv, _, _ = _px(model, data, point)
        assert seg[_rc(uv)] == _gid(model, name), name
    # red pixels in the RGB image are exactly the red geom's segment (interior)
    img = r.rgb(data, "cam")
    red_px = (img[..., 0] > 150) & (img[..., 1] < 60) & (img[..., 2] < 60)
    assert red_px.sum() > 500
    assert np.mean(seg[red_px] == _gid(model, "red")) > 0.99


def test_render_all_matches_single_calls(scene):
    model, data, r = scene
    out = r.render_all(data, "cam")
    assert np.array_equal(out.rgb, r.rgb(data, "cam"))
    assert np.array_equal(out.depth, r.depth(data, "cam"))
    assert np.array_equal(out.seg, r.segmentation(data, "cam"))
    # seg and depth sharing one hide set come out of one pass, still identical
    both = r.render_all(data, "cam", rgb=False, seg_hide_groups=(2, 3))
    assert both.rgb is None
    assert np.array_equal(both.depth, out.depth)
    assert np.array_equal(both.seg, r.segmentation(data, "cam", hide_groups=(2, 3)))
    only = r.render_all(data, "cam", rgb=False, seg=False)
    assert only.rgb is None and only.seg is None and np.array_equal(only.depth, out.depth)


def test_depth_matches_mujoco_renderer(scene):
    """Same linearisation as mujoco.Renderer (which reports zfar where we report +inf)."""
    model, data, r = scene
    ref = mujoco.Renderer(model, H, W)
    try:
        opt = mujoco.MjvOption()
        opt.geomgroup[2] = opt.geomgroup[3] = 0
        opt.sitegroup[:] = 0
        ref.enable_depth_rendering()
        ref.update_scene(data, "cam", scene_option=opt)
        expected = ref.render()
    finally:
        ref.close()
    ours = r.depth(data, "cam")
    fin = np.isfinite(ours)
    assert fin.mean() > 0.5
    np.testing.assert_allclose(ours[fin], expected[fin], rtol=1e-6)
    zfar = model.vis.map.zfar * model.stat.extent
    np.testing.assert_allclose(expected[~fin], zfar, rtol=1e-3)


def test_shadows_and_reflections_switch(scene):
    model, data, r = scene
    plain = r.rgb(data, "cam")
    assert r.shadows is False and r.reflections is False
    with pytest.raises(ValueError, match="shadows=True"):  # no shadow map was allocated
        r.rgb(data, "cam", shadows=True)
    from sim2d3d.render import SceneRenderer

    lit = SceneRenderer(model, width=r.width, height=r.height, shadows=True)
    try:
        shadow = lit.rgb(data, "cam")
        assert shadow.shape == plain.shape
        assert (shadow != plain).any(axis=2).sum() > 100  # the boxes cast visible shadows
        assert np.array_equal(plain, lit.rgb(data, "cam", shadows=False))  # per-call off = a shadowless render
        assert np.array_equal(shadow, lit.rgb(data, "cam"))  # per-call flags do not stick
    finally:
        lit.close()


def test_free_camera(scene):
    model, data, r = scene
    fc = cam.FreeCamera(pos=(1.2, -0.9, 0.9), lookat=(0, 0, 0.08))
    img = r.rgb(data, fc)
    seg = r.segmentation(data, fc)
    K = r.intrinsics(fc)
    T = r.camera_pose(data, fc)
    uv, z = cam.project(np.array([[0, 0, 0.08]]), K, T)
    assert np.allclose(uv[0], [W / 2, H / 2], atol=1e-6)  # looks at its target
    assert seg[H // 2, W // 2] == _gid(model, "red")
    px = img[H // 2, W // 2].astype(int)
    assert px[0] > 60 and px[1] < 30 and px[2] < 30, px  # red side face (lit from above)
    # pose agrees with what mjv_updateScene computed for the free camera (mono rendering uses
    # the average of the two stereo eyes, which sit +-ipd/2 apart)
    def head(scene):
        pos = np.mean([c.pos for c in scene.camera], axis=0)
        fwd = np.mean([c.forward for c in scene.camera], axis=0)
        up = np.mean([c.up for c in scene.camera], axis=0)
        return pos, fwd, up

    pos, fwd, up = head(r.scene)
    np.testing.assert_allclose(T[:3, 3], pos, atol=1e-5)
    np.testing.assert_allclose(T[:3, 2], fwd, atol=1e-5)
    np.testing.assert_allclose(-T[:3, 1], up, atol=1e-5)
    # default free camera (-1) pose also agrees
    r.rgb(data, -1)
    T = r.camera_pose(data, -1)
    pos, fwd, up = head(r.scene)
    np.testing.assert_allclose(T[:3, 3], pos, atol=1e-5)
    np.testing.assert_allclose(T[:3, 2], fwd, atol=1e-5)
    np.testing.assert_allclose(-T[:3, 1], up, atol=1e-5)
    # fixed camera: the same average is data.cam_xpos / cam_xmat
    r.rgb(data, "cam")
    pos, fwd, up = head(r.scene)
    T = r.camera_pose(data, "cam")
    np.testing.assert_allclose(T[:3, 3], pos, atol=1e-5)
    np.testing.assert_allclose(T[:3, 2], fwd, atol=1e-5)


def test_bad_camera_and_groups(scene):
    model, data, r = scene
    with pytest.raises(ValueError):
        r.rgb(data, "nope")
    with pytest.raises(ValueError):
        r.rgb(data, 5)
    with pytest.raises(ValueError):
        r.depth(data, "cam", hide_groups=(6,))


# -------------------------------------------------------------------------------------- GL context


def test_one_gl_context_for_many_renderers_and_models():
    ctx = _gl_or_skip()
    from sim2d3d.render import SceneRenderer, get_gl_context
    from sim2d3d.render import renderer as rmod

    m1 = mujoco.MjModel.from_xml_string(SCENE)
    m2 = mujoco.MjModel.from_xml_string(OTHER)
    d1, d2 = mujoco.MjData(m1), mujoco.MjData(m2)
    mujoco.mj_forward(m1, d1)
    mujoco.mj_forward(m2, d2)
    r1 = SceneRenderer(m1, 320, 240)
    r2 = SceneRenderer(m2, 800, 600)  # bigger than the model's default offscreen buffer
    assert m2.vis.global_.offwidth >= 800 and m2.vis.global_.offheight >= 600
    assert r1._ctx is r2._ctx is ctx is get_gl_context()
    a1 = r1.rgb(d1, "cam")
    s2 = r2.segmentation(d2, "c")
    assert a1.shape == (240, 320, 3) and s2.shape == (600, 800)
    assert s2[300, 400] == 0  # the ball
    assert np.array_equal(r1.rgb(d1, "cam"), a1)  # interleaving models does not disturb either
    r1.close()
    r2.close()
    with pytest.raises(RuntimeError):
        r1.rgb(d1, "cam")
    r1.close()  # idempotent

    n_live = len(rmod._LIVE)
    first = None
    for i in range(20):
        m = m1 if i % 2 else m2
        d = d1 if i % 2 else d2
        with SceneRenderer(m, 160, 120) as r:
            img = r.rgb(d, "cam" if i % 2 else "c")
            assert r._ctx is ctx
            if i == 1:
                first = img
            elif i % 2:
                assert np.array_equal(img, first)
    for _ in range(20):  # not closed explicitly: freed when garbage-collected
        r = SceneRenderer(m2, 64, 48)
        r.depth(d2, "c")
    del r
    import gc

    gc.collect()
    assert len(rmod._LIVE) == n_live
    assert get_gl_context() is ctx


def test_coexists_with_mujoco_renderer():
    """Another GL context made current in between (mujoco.Renderer) does not break ours."""
    _gl_or_skip()
    from sim2d3d.render import SceneRenderer

    m = mujoco.MjModel.from_xml_string(OTHER)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    with SceneRenderer(m, 160, 120) as r:
        before = r.rgb(d, "c")
        other = mujoco.Renderer(m, 120, 160)
        other.update_scene(d, "c")
        other.render()
        after = r.rgb(d, "c")
        other.close()
        assert np.array_equal(before, after)
        assert np.array_equal(before, r.rgb(d, "c"))


def test_msaa_off_keeps_depth_and_segmentation(scene):
    model, data, r = scene
    from sim2d3d.render import SceneRenderer

    samples = model.vis.quality.offsamples
    with SceneRenderer(model, W, H, msaa=0) as fast:
        assert fast.msaa == 0 and model.vis.quality.offsamples == samples  # model untouched
        a, b = r.render_all(data, "cam"), fast.render_all(data, "cam")
    assert np.array_equal(a.seg, b.seg)
    np.testing.assert_array_equal(a.depth, b.depth)
    assert np.abs(a.rgb.astype(int) - b.rgb.astype(int)).mean() < 2.0  # only edges differ


def test_import_only_lists_and_the_first_render_probes():
    code = (
        "import os, sys; os.environ.pop('MUJOCO_GL', None); os.environ.pop('PYOPENGL_PLATFORM', None)\n"
        "import sim2d3d\n"
        "from sim2d3d.render import gl\n"
        "print(gl.backend_info().source)\n"
        "from sim2d3d.render import get_gl_context\n"
        "get_gl_context()\n"
        "print(gl.backend_info().source)\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["listed", "probed"]


def test_a_listed_backend_that_fails_its_probe_says_what_to_do(fresh_gl):
    fresh_gl.setitem(gl._LISTS, "egl", lambda: (True, "1 EGL device(s) listed"))
    fresh_gl.setitem(gl._LISTS, "osmesa", lambda: (True, "libOSMesa.so.8 loads"))
    fresh_gl.setitem(gl._PROBES, "egl", lambda: (False, "device 0: eglInitialize failed"))
    with pytest.warns(RuntimeWarning, match="mujoco was imported"):  # it is, in this test process
        assert gl.select_gl_backend(force=True, quick=True) == "egl"
    assert gl.backend_info().source == "listed"
    with pytest.raises(gl.GLBackendError) as err:
        gl.select_gl_backend()
    assert "eglInitialize failed" in str(err.value) and "MUJOCO_GL=osmesa" in str(err.value)


def test_a_listed_backend_that_passes_its_probe_is_confirmed(fresh_gl):
    fresh_gl.setitem(gl._LISTS, "egl", lambda: (False, "libEGL.so.1 not found"))
    fresh_gl.setitem(gl._LISTS, "osmesa", lambda: (True, "libOSMesa.so.8 loads"))
    fresh_gl.setitem(gl._PROBES, "osmesa", lambda: (True, "OSMesa (fake)"))
    with pytest.warns(RuntimeWarning, match="mujoco was imported"):
        assert gl.select_gl_backend(force=True, quick=True) == "osmesa"
    assert gl.select_gl_backend() == "osmesa"
    assert gl.backend_info() == gl.GLBackendInfo("osmesa", "probed", "OSMesa (fake)")


def test_first_draw_draws_and_leaves_nothing_open():
    from sim2d3d.render.context import _LIVE
    from sim2d3d.render.warm import first_draw

    before = len(_LIVE)
    assert first_draw() > 0.0
    assert len(_LIVE) == before  # its renderer is closed again
