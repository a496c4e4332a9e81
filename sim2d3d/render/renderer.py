"""Offscreen MuJoCo rendering with one GL context per process: RGB, metric depth, segmentation.

- One GL context per process (:func:`get_gl_context`, :mod:`sim2d3d.render.context`): created
  lazily for the backend chosen by :mod:`sim2d3d.render.gl`, made current at creation, shared by
  every :class:`SceneRenderer` and model. Each renderer re-asserts it as current before each pass
  (``eglMakeCurrent`` on an already current context costs ~5 us), so other GL users in the process
  (``mujoco.Renderer``, dm_control) cannot silently break us. Rendering is single-threaded: use renderers from one thread.
- Each :class:`SceneRenderer` owns an ``MjrContext`` (GPU copies of its model's meshes / textures
  and an offscreen framebuffer) and an ``MjvScene``. The model's ``vis.global_.offwidth/offheight``
  are raised to the requested size (only ever increased) before the ``MjrContext`` is made.
- Images are top-row-first (row 0 = top of the picture), matching docs/ARCHITECTURE.md.
- ``depth``: camera-frame z [m] (along the optical axis, not Euclidean distance), linearised from the
  reversed-Z depth buffer exactly like ``mujoco.Renderer`` (znear / zfar = ``model.vis.map.znear /
  zfar * model.stat.extent``). Background (nothing drawn, or beyond zfar) is ``+inf``
  (:data:`DEPTH_BACKGROUND`). Depth is rendered in segmentation mode (no MSAA blending at edges,
  no skybox, no reflections), so every pixel is the depth of exactly one surface at its centre.
- ``segmentation``: geom id per pixel (int32), ``-1`` for background and for non-geom objects
  (sites, tendons, ...). Sites are not drawn at all unless ``show_sites=True``.
- Shadows and reflections are off by default (640x480, llvmpipe, no MSAA, simple scene with a
  shadow-casting light: ~7 ms RGB without vs ~45 ms with shadows); switch them on per renderer or
  per call. ``msaa=0`` (or ``<quality offsamples="0"/>``) roughly halves RGB time; depth and
  segmentation are identical either way.
- ``hide_groups``: geom groups (0..5) left out via ``MjvOption.geomgroup``. As in MuJoCo's viewer,
  groups 3-5 (collision and helper geoms) are hidden by default everywhere (``HIDDEN_GROUPS``); the
  depth used for lifting also hides the robot's visual group 2 (``DEPTH_HIDDEN_GROUPS``).
"""

from __future__ import annotations

from typing import Any, Iterable, NamedTuple, Sequence, Union

# First: importing the context module chooses the GL backend before mujoco is imported.
from sim2d3d.render.context import (  # noqa: F401  (GL_MAX_SIZE, _LIVE ... re-exported)
    _LIVE,
    GL_MAX_SIZE,
    _gl_context_class,
    _shutdown,
    get_gl_context,
    make_current_if_open,
)

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from sim2d3d.camera import (  # noqa: E402
    FreeCamera,
    camera_intrinsics,
    camera_pose,
    free_camera_params,
)

__all__ = [
    "DEPTH_BACKGROUND",
    "FreeCamera",
    "RenderOutput",
    "SceneRenderer",
    "get_gl_context",
    "GL_MAX_SIZE",
]

DEPTH_BACKGROUND = np.inf
"""Depth value of pixels where nothing is drawn (or the surface is beyond zfar)."""

Camera = Union[str, int, FreeCamera, "mujoco.MjvCamera"]

_NGROUP = int(mujoco.mjNGROUP)


class RenderOutput(NamedTuple):
    rgb: np.ndarray | None  # (H, W, 3) uint8
    depth: np.ndarray | None  # (H, W) float32 [m], +inf background
    seg: np.ndarray | None  # (H, W) int32 geom id, -1 background


HIDDEN_GROUPS = (3, 4, 5)
"""Groups MuJoCo hides by default: collision (3) and helper geoms."""
DEPTH_HIDDEN_GROUPS = (2, 3, 4, 5)
"""Depth for lifting: also hide the robot's visual geoms (group 2)."""


def _groups(hide_groups: Iterable[int]) -> tuple[int, ...]:
    out = tuple(sorted({int(g) for g in hide_groups}))
    if any(not 0 <= g < _NGROUP for g in out):
        raise ValueError(f"geom groups must be in [0, {_NGROUP}), got {out}")
    return out


class SceneRenderer:
    """Renders RGB / metric depth / geom segmentation of one model from any of its cameras.

    ``camera``: camera name, camera id (``-1``: MuJoCo's default free camera), a
    :class:`~sim2d3d.camera.FreeCamera` ``(pos, lookat)``, or an ``mujoco.MjvCamera``.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        width: int = 640,
        height: int = 480,
        *,
        shadows: bool = False,
        reflections: bool = False,
        show_sites: bool = False,
        max_geom: int = 2000,
        msaa: int | None = None,
    ) -> None:
        """``msaa``: samples of the offscreen buffer; ``None`` keeps the model's
        ``vis.quality.offsamples`` (MuJoCo default 4), ``0`` roughly halves RGB time under llvmpipe
        and does not change depth / segmentation. ``max_geom``: capacity of the MjvScene."""
        self._mjr: mujoco.MjrContext | None = None
        if width <= 0 or height <= 0:
            raise ValueError(f"image size must be positive, got {width}x{height}")
        self._model = model
        self._width, self._height = int(width), int(height)
        self.shadows, self.reflections = bool(shadows), bool(reflections)
        self._ctx = get_gl_context()
        self._ctx.make_current()
        self._mjr = self._make_context(model, msaa)
        self.msaa = int(self._mjr.offSamples)
        if self._mjr.offWidth < self._width or self._mjr.offHeight < self._height:
            raise ValueError(
                f"offscreen buffer {self._mjr.offWidth}x{self._mjr.offHeight} smaller than "
                f"{self._width}x{self._height} (GL_MAX_RENDERBUFFER_SIZE?)"
            )
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._mjr)
        self._mjr.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self._scene = mujoco.MjvScene(model, maxgeom=max_geom)
        self._option = mujoco.MjvOption()
        if not show_sites:
            self._option.sitegroup[:] = 0
        self._rect = mujoco.MjrRect(0, 0, self._width, self._height)
        self._rgb_buf = np.empty((self._height, self._width, 3), np.uint8)
        self._depth_buf = np.empty((self._height, self._width), np.float32)
        _LIVE.add(self)

    def _make_context(self, model: mujoco.MjModel, msaa: int | None) -> mujoco.MjrContext:
        """An MjrContext whose buffers are just what this renderer needs: the offscreen buffer of
        the image size (not the model's larger `offwidth`), a shadow map only when shadows are
        on; under llvmpipe this cuts context creation several-fold. The model keeps its settings,
        except that its `offwidth` / `offheight` grow to at least the image size (as before, so other
        renderers of the model, e.g. mujoco.Renderer, can render that size too)."""
        if msaa is not None and msaa < 0:
            raise ValueError(f"msaa must be >= 0, got {msaa}")
        g, q = model.vis.global_, model.vis.quality
        saved = (int(g.offwidth), int(g.offheight), int(q.offsamples), int(q.shadowsize))
        g.offwidth, g.offheight = self._width, self._height
        if msaa is not None:
            q.offsamples = int(msaa)
        if not self.shadows:
            q.shadowsize = 0
        try:
            return mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_50)
        finally:
            g.offwidth, g.offheight, q.offsamples, q.shadowsize = saved
            g.offwidth, g.offheight = max(saved[0], self._width), max(saved[1], self._height)

    # ---------------------------------------------------------------------------------- properties
    @property
    def model(self) -> mujoco.MjModel:
        return self._model

    @property
    def width(self) -> int:
        return self._width

    @property
    def height(self) -> int:
        return self._height

    @property
    def scene(self) -> mujoco.MjvScene:
        return self._scene

    @property
    def option(self) -> mujoco.MjvOption:
        """The MjvOption used for scene updates (geomgroup is overwritten on each call)."""
        return self._option

    def intrinsics(self, camera: Camera) -> np.ndarray:
        """3x3 K of ``camera`` at this renderer's size (pixel centres at j + 0.5)."""
        return camera_intrinsics(self._model, camera, self._width, self._height)

    def camera_pose(self, data: mujoco.MjData, camera: Camera) -> np.ndarray:
        """4x4 OpenCV-convention T_world_cam of ``camera``."""
        return camera_pose(self._model, data, camera)

    # ------------------------------------------------------------------------------------ internals
    def _check_open(self) -> mujoco.MjrContext:
        if self._mjr is None:
            raise RuntimeError("SceneRenderer used after close()")
        return self._mjr

    def _mjv_camera(self, camera: Camera) -> mujoco.MjvCamera:
        if isinstance(camera, mujoco.MjvCamera):
            return camera
        cam = mujoco.MjvCamera()
        if isinstance(camera, FreeCamera):
            lookat, dist, az, el = free_camera_params(camera.pos, camera.lookat)
            cam.type = mujoco.mjtCamera.mjCAMERA_FREE
            cam.lookat[:] = lookat
            cam.distance, cam.azimuth, cam.elevation = dist, az, el
            return cam
        if isinstance(camera, str):
            cid = mujoco.mj_name2id(self._model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
            if cid < 0:
                raise ValueError(f"no camera named {camera!r}")
        else:
            cid = int(camera)
            if not -1 <= cid < self._model.ncam:
                raise ValueError(f"camera id {cid} out of range [-1, {self._model.ncam})")
        if cid == -1:
            cam.type = mujoco.mjtCamera.mjCAMERA_FREE
            mujoco.mjv_defaultFreeCamera(self._model, cam)
        else:
            cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
            cam.fixedcamid = cid
        return cam

    def _update(self, data: mujoco.MjData, cam: mujoco.MjvCamera, hide: tuple[int, ...]) -> None:
        gg = self._option.geomgroup
        gg[:] = 1
        for g in hide:
            gg[g] = 0
        mujoco.mjv_updateScene(self._model, data, self._option, None, cam,
                               mujoco.mjtCatBit.mjCAT_ALL, self._scene)

    def _render(self, ids: bool, shadows: bool = False, reflections: bool = False) -> None:
        mjr = self._check_open()
        if shadows and not self.shadows:
            raise ValueError("this renderer was made with shadows=False (no shadow map): make it with shadows=True")
        self._ctx.make_current()
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, mjr)
        f = self._scene.flags
        R = mujoco.mjtRndFlag
        f[R.mjRND_SEGMENT] = ids
        f[R.mjRND_IDCOLOR] = ids
        f[R.mjRND_SHADOW] = shadows and not ids
        f[R.mjRND_REFLECTION] = reflections and not ids
        f[R.mjRND_SKYBOX] = not ids
        mujoco.mjr_render(self._rect, self._scene, mjr)

    def _read_rgb(self) -> np.ndarray:
        mujoco.mjr_readPixels(self._rgb_buf, None, self._rect, self._mjr)
        return self._rgb_buf[::-1].copy()

    def _read_ids(self, want_depth: bool) -> tuple[np.ndarray, np.ndarray | None]:
        mujoco.mjr_readPixels(self._rgb_buf, self._depth_buf if want_depth else None, self._rect,
                              self._mjr)
        seg = self._decode_seg(self._rgb_buf[::-1])
        return seg, (self._linearize(self._depth_buf[::-1]) if want_depth else None)

    def _read_depth(self) -> np.ndarray:
        mujoco.mjr_readPixels(None, self._depth_buf, self._rect, self._mjr)
        return self._linearize(self._depth_buf[::-1])

    def _linearize(self, raw: np.ndarray) -> np.ndarray:
        """Reversed-Z buffer in [0, 1] (0 = far) -> camera z [m]; identical to mujoco.Renderer."""
        extent = self._model.stat.extent
        znear = np.float32(self._model.vis.map.znear * extent)
        zfar = np.float32(self._model.vis.map.zfar * extent)
        raw64 = raw.astype(np.float64)
        if self._scene.camera[0].orthographic:
            out = zfar - raw64 * (zfar - znear)
        else:
            c_coef = -(zfar + znear) / (zfar - znear)
            d_coef = -(np.float32(2) * zfar * znear) / (zfar - znear)
            c_coef = np.float32(-0.5) * c_coef - np.float32(0.5)
            d_coef = np.float32(-0.5) * d_coef
            with np.errstate(divide="ignore"):
                out = d_coef / (raw64 + c_coef)
        depth = out.astype(np.float32)
        depth[raw <= 0.0] = DEPTH_BACKGROUND
        return depth

    def _decode_seg(self, rgb: np.ndarray) -> np.ndarray:
        scene = self._scene
        n = scene.ngeom
        lut = np.full(n + 2, -1, np.int32)  # index 0: background; n + 1: anything unexpected
        geom_type = int(mujoco.mjtObj.mjOBJ_GEOM)
        for g in scene.geoms[:n]:
            if g.segid >= 0 and g.objtype == geom_type:
                lut[g.segid + 1] = g.objid
        if n + 1 < 256:  # ids fit in the red channel; green and blue are 0
            lut256 = np.full(256, -1, np.int32)
            lut256[: n + 1] = lut[: n + 1]
            return lut256[rgb[..., 0]]
        ids = rgb[..., 0].astype(np.int32)
        ids |= rgb[..., 1].astype(np.int32) << 8
        ids |= rgb[..., 2].astype(np.int32) << 16
        np.minimum(ids, n + 1, out=ids)
        return lut[ids]

    def _flag(self, value: bool | None, default: bool) -> bool:
        return default if value is None else bool(value)

    # ---------------------------------------------------------------------------------- public API
    def rgb(
        self,
        data: mujoco.MjData,
        camera: Camera,
        *,
        hide_groups: Sequence[int] = HIDDEN_GROUPS,
        shadows: bool | None = None,
        reflections: bool | None = None,
    ) -> np.ndarray:
        """(H, W, 3) uint8 colour image, top row first."""
        self._update(data, self._mjv_camera(camera), _groups(hide_groups))
        self._render(False, self._flag(shadows, self.shadows),
                     self._flag(reflections, self.reflections))
        return self._read_rgb()

    def depth(self, data: mujoco.MjData, camera: Camera, hide_groups: Sequence[int] = DEPTH_HIDDEN_GROUPS
              ) -> np.ndarray:
        """(H, W) float32 camera-frame z [m]; ``+inf`` where nothing is drawn. Robot hidden by default."""
        self._update(data, self._mjv_camera(camera), _groups(hide_groups))
        self._render(True)
        return self._read_depth()

    def segmentation(self, data: mujoco.MjData, camera: Camera, hide_groups: Sequence[int] = HIDDEN_GROUPS
                     ) -> np.ndarray:
        """(H, W) int32 geom id per pixel; ``-1`` for background and non-geom objects."""
        self._update(data, self._mjv_camera(camera), _groups(hide_groups))
        self._render(True)
        return self._read_ids(False)[0]

    def render_all(
        self,
        data: mujoco.MjData,
        camera: Camera,
        *,
        rgb: bool = True,
        depth: bool = True,
        seg: bool = True,
        rgb_hide_groups: Sequence[int] = HIDDEN_GROUPS,
        depth_hide_groups: Sequence[int] = DEPTH_HIDDEN_GROUPS,
        seg_hide_groups: Sequence[int] = HIDDEN_GROUPS,
        shadows: bool | None = None,
        reflections: bool | None = None,
    ) -> RenderOutput:
        """RGB, depth and segmentation of one state with as few scene updates / passes as possible.

        Scene updates are shared between outputs with the same hide-group set, and depth comes out
        of the segmentation pass when both hide the same groups. With the defaults (depth hides
        the robot, segmentation does not) that is 2 scene updates and 3 GL passes.
        """
        cam = self._mjv_camera(camera)
        wanted = [(k, _groups(h)) for k, w, h in (("rgb", rgb, rgb_hide_groups),
                                                   ("seg", seg, seg_hide_groups),
                                                   ("depth", depth, depth_hide_groups)) if w]
        groups: dict[tuple[int, ...], list[str]] = {}
        for k, h in wanted:  # outputs sharing a hide set share one mjv_updateScene
            groups.setdefault(h, []).append(k)
        out: dict[str, np.ndarray | None] = {"rgb": None, "depth": None, "seg": None}
        for h, keys in groups.items():
            self._update(data, cam, h)
            if "rgb" in keys:
                self._render(False, self._flag(shadows, self.shadows),
                             self._flag(reflections, self.reflections))
                out["rgb"] = self._read_rgb()
            if "seg" in keys:  # depth of the same hide set comes out of the same pass
                self._render(True)
                out["seg"], d = self._read_ids("depth" in keys)
                if d is not None:
                    out["depth"] = d
            elif "depth" in keys:
                self._render(True)
                out["depth"] = self._read_depth()
        return RenderOutput(out["rgb"], out["depth"], out["seg"])

    def close(self) -> None:
        """Free the MjrContext (GL objects of this renderer). The shared GL context stays."""
        mjr, self._mjr = self._mjr, None
        if mjr is not None:
            try:
                make_current_if_open()
                mjr.free()
            finally:
                _LIVE.discard(self)

    def __enter__(self) -> "SceneRenderer":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # noqa: BLE001 - interpreter shutdown
            pass
