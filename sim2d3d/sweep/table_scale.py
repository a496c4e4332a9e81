"""Pixels -> millimetres on the table, per scene, from the scene's own camera.

A 2D error of d px at image point (u, v) is, on a plane facing the camera at depth Z [m] (camera-frame
z), a displacement of ``d * Z / f`` [m] (pinhole, f = fx = fy in pixels). Here Z is the depth of the
*table* at the target: the ray through the ground-truth trace's first point (the target / contact
point the answer aims at; the image centre where a record has no trace) cut with the table plane
``z = TABLE_TOP_Z``. The scale is ``1000 Z / f`` [mm/px]; a scene's is the median over (up to
`MAX_SEEDS`) of its seeds in the sweep. The table is seen obliquely, so along the viewing direction a
pixel covers ``1 / cos(tilt)`` more of the table than this: the figure is the fronto-parallel scale,
the size of an error measured across the line of sight.

The camera comes from the scene rebuilt with the record's config (scene fields, render size, robot),
so a camera jitter or another render size is followed; nothing is read from privileged state but the
camera. A scene that cannot be rebuilt (e.g. a robot file no longer there) has no mm figures.
"""

from __future__ import annotations

import warnings
from functools import lru_cache

import numpy as np

from sim2d3d.camera import camera_intrinsics, camera_pose, intersect_plane_z, pixel_rays

MAX_SEEDS = 8
"""At most this many seeds of a scene are rebuilt for its scale."""


def mm_per_px_at(K, T_world_cam, pixel, table_z: float) -> float:
    """1000 Z / fx [mm/px], Z the camera-frame depth of the table plane `table_z` at `pixel` (u, v)."""
    origin, d = pixel_rays(np.asarray(pixel, float).reshape(1, 2), K, T_world_cam)
    p = intersect_plane_z(origin, d, table_z)[0]
    if not np.all(np.isfinite(p)):
        return float("nan")
    depth = float((p - T_world_cam[:3, 3]) @ T_world_cam[:3, 2])
    return 1000.0 * depth / float(K[0, 0])


def _target_pixel(record, width: int, height: int) -> tuple[float, float]:
    gt = record.ground_truth
    if gt is not None and gt.trace:
        x, y = gt.trace[0]
        return (float(x) * width / 1000.0, float(y) * height / 1000.0)
    return (width / 2.0, height / 2.0)


@lru_cache(maxsize=256)
def _camera(scene: str, seed: int, task_items: tuple, width: int, height: int, robot: tuple, camera: str = ""):
    from omegaconf import OmegaConf

    from sim2d3d.config.scene import task_config
    from sim2d3d.tasks.registry import make_task

    cfg = OmegaConf.create({"scene": scene, "task": dict(task_items)})
    ep = make_task(scene, task_config(cfg)).build(seed, robot[0], robot[1], camera=camera or None)
    return camera_intrinsics(ep.model, ep.camera, width, height), camera_pose(ep.model, ep.data, ep.camera)


def _frozen(v):
    return tuple(_frozen(x) for x in v) if isinstance(v, (list, tuple)) else v


FRONT_DEFAULT_BEFORE_SCHEMA = 5
"""Records older than this schema with no `camera` in their config were seen from `front` (every
scene's own camera then; `near` since)."""


def record_camera(record) -> str:
    """The named camera `record` was seen from ("" = the scene's own as it is declared today)."""
    camera = str((record.config or {}).get("camera") or "")
    return camera or ("front" if int(record.schema) < FRONT_DEFAULT_BEFORE_SCHEMA else "")


def record_mm_per_px(record) -> float:
    """The mm/px scale at one record's target (NaN when its scene cannot be rebuilt)."""
    from sim2d3d.tasks.base import TABLE_TOP_Z

    cfg = record.config or {}
    render, robot = cfg.get("render") or {}, cfg.get("robot") or {}
    W, H = int(render.get("width", 640)), int(render.get("height", 480))
    task_items = tuple(sorted((k, _frozen(v)) for k, v in (cfg.get("task") or {}).items()))
    K, T = _camera(record.scene, int(record.seed), task_items, W, H, (robot.get("kind", "ours"), robot.get("path")),
                   record_camera(record))
    return mm_per_px_at(K, T, _target_pixel(record, W, H), TABLE_TOP_Z)


def scene_mm_per_px(records) -> dict[str, float]:
    """Median mm/px per scene over up to MAX_SEEDS of its seeds (NaN for a scene that cannot be rebuilt)."""
    by_scene: dict[str, dict[int, object]] = {}
    for r in records:
        seeds = by_scene.setdefault(r.scene, {})
        if len(seeds) < MAX_SEEDS and int(r.seed) not in seeds:
            seeds[int(r.seed)] = r
    out = {}
    for scene, seeds in by_scene.items():
        try:
            vals = [record_mm_per_px(r) for r in seeds.values()]
        except Exception as e:  # noqa: BLE001 - a scale never costs the table
            warnings.warn(f"{scene}: no px->mm scale: {type(e).__name__}: {e}", RuntimeWarning, stacklevel=2)
            vals = []
        vals = [v for v in vals if np.isfinite(v)]
        out[scene] = float(np.median(vals)) if vals else float("nan")
    return out
