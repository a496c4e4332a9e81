"""`perturb.camera`: the episode's camera moved about the point it looks at (azimuth, elevation, distance)
and its vertical field of view changed, as LIBERO-Plus's camera axis does.

The point looked at is the one on the camera's optical axis at its named view's distance
(`sim2d3d.camera.views`): the view's `lookat` itself, or, under `scene.camera_jitter`, the point the
jittered camera looks at, so the jitter stays honoured. The new pose is written into the compiled model
(`model.cam_pos` / `cam_quat` / `cam_fovy` of `episode.camera`, a worldbody camera: world frame) and
`mj_forward` run, so everything that reads the camera from the model moves with it: the renders, K and
T_world_cam (`pipeline.observe`), hence the ground-truth box and trace and the lift. Nothing else of the
episode changes (the scene's draws, the object poses, the instruction).

A draw that would cut a task object (any scene object but the distractors and the table: every corner
of its geoms' bounding boxes must project inside the image, `IN_VIEW_MARGIN` from its edges, at the
default render aspect), put the camera outside the studio room or below `MIN_HEIGHT_M` above the
table, or tilt it past `ELEVATION_LIMITS_DEG` (never straight down) is redrawn from the axis's own
generator, up to `MAX_TRIES` draws in all; the record's `redraws` counts them, and `in_view` is false
when none fitted (the last draw is kept). So is a draw from which a point of the expert's path (the
ground-truth trace: where the answer's points lift from) or of the affordance object (the corners of
its geoms' boxes shrunk by `INNER_SCALE`: its lower part too, where the lift finds what it stands on)
is hidden behind anything but the affordance object itself (`hidden_points`: a low view that puts a
peg behind its sorter box); the record's `hidden_redraws` counts those.
"""

from __future__ import annotations

from typing import NamedTuple

import mujoco
import numpy as np

from sim2d3d.camera.mujoco_camera import T_world_cam_look_at, camera_id, look_at_quat
from sim2d3d.camera.pinhole import intrinsics, project
from sim2d3d.camera.views import camera_view
from sim2d3d.config.sections import RenderConfig
from sim2d3d.library.look import BACK_WALL_X, FLOOR_Z, SIDE_WALL_Y, WALL_HEIGHT
from sim2d3d.perturb.axis import EPISODE, Axis, signed_band
from sim2d3d.render.renderer import HIDDEN_GROUPS

AZIMUTH_DEG = (3.0, 8.0, 15.0, 24.0)
"""Band edges of the azimuth offset about the look-at point's vertical [deg]: level k draws
|offset| in [AZIMUTH_DEG[k-1], AZIMUTH_DEG[k]), either sign."""
ELEVATION_DEG = (2.0, 5.0, 9.0, 14.0)
"""Band edges of the elevation offset [deg] (+: the camera higher, looking down more steeply)."""
DISTANCE_FRAC = (0.02, 0.05, 0.10, 0.16)
"""Band edges of the distance change as a fraction of the view's distance (scale 1 +- it)."""
FOVY_DEG = (2.0, 4.0, 7.0, 10.0)
"""Band edges of the vertical field of view's change [deg], either sign."""

LEVELS = {
    1: "orbit about the look-at point: azimuth +-3-8 deg, elevation +-2-5 deg, distance x(1 +- 0.02-0.05), "
       "vertical field of view +-2-4 deg",
    2: "azimuth +-8-15 deg, elevation +-5-9 deg, distance x(1 +- 0.05-0.10), field of view +-4-7 deg",
    3: "azimuth +-15-24 deg, elevation +-9-14 deg, distance x(1 +- 0.10-0.16), field of view +-7-10 deg",
}

MAX_TRIES = 20
"""Draws tried in all before the last one is kept with `in_view: false`."""
ELEVATION_LIMITS_DEG = (10.0, 70.0)
"""The camera's elevation above its look-at point must stay in this range [deg] (never straight down)."""
MIN_HEIGHT_M = 0.15
"""The camera stays this far above the table top (z = 0) [m]."""
ROOM_MARGIN_M = 0.3
"""...and this far inside the studio room's walls (x > BACK_WALL_X, y > SIDE_WALL_Y), below their top [m]."""
IN_VIEW_MARGIN = 0.01
"""Task objects' box corners must project this fraction of the image's side inside its edges."""
INNER_SCALE = 0.5
"""The affordance object's sample points: its geoms' bounding-box corners shrunk about the centre by this."""
HIDDEN_TOL_M = 0.01
"""A path point counts as hidden when something other than the affordance object is hit on the way from
the camera more than this [m] before the point."""
DRAWN_GROUPS = tuple(int(g not in HIDDEN_GROUPS) for g in range(6))
"""The geom groups the colour image draws (mj_ray's geomgroup): what can hide a point from the camera."""
ASPECT = RenderConfig().width / RenderConfig().height
"""The image aspect (width / height) the in-view check assumes: the default render's (4:3)."""


class Orbit(NamedTuple):
    """A camera as seen from the point it looks at: `lookat_world` [m], `distance_m`, `azimuth_deg` (of the
    camera about +z, from +x), `elevation_deg` (of the camera above the look-at point's horizontal) and
    its vertical field of view `fovy_deg`."""

    lookat_world: np.ndarray
    distance_m: float
    azimuth_deg: float
    elevation_deg: float
    fovy_deg: float

    def pos_world(self) -> np.ndarray:
        """The camera's position [m]."""
        a, e = np.deg2rad(self.azimuth_deg), np.deg2rad(self.elevation_deg)
        return self.lookat_world + self.distance_m * np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])


def orbit_of(pos_world, quat_world, fovy_deg: float, distance_m: float) -> Orbit:
    """The orbit of a camera at `pos_world` with MuJoCo orientation `quat_world` (w, x, y, z; it looks along
    its -z) about the point `distance_m` along its optical axis."""
    pos = np.asarray(pos_world, float)
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat_world, float))
    forward = -R.reshape(3, 3)[:, 2]
    lookat = pos + distance_m * forward
    v = pos - lookat
    return Orbit(lookat, float(distance_m), float(np.degrees(np.arctan2(v[1], v[0]))),
                 float(np.degrees(np.arctan2(v[2], np.hypot(v[0], v[1])))), float(fovy_deg))


def moved(orbit: Orbit, values: dict) -> Orbit:
    """`orbit` offset by a draw's `azimuth_deg`, `elevation_deg`, `distance_scale` and `fovy_change_deg`."""
    return Orbit(orbit.lookat_world, orbit.distance_m * float(values["distance_scale"]),
                 orbit.azimuth_deg + float(values["azimuth_deg"]), orbit.elevation_deg + float(values["elevation_deg"]),
                 orbit.fovy_deg + float(values["fovy_change_deg"]))


def draw(level: int, rng: np.random.Generator, split: str = "in") -> dict:
    """One draw of the offsets (8 uniform draws whatever the level). `level` is kept for `apply`'s redraws
    (it leaves it out of the record, which states the level)."""
    az = signed_band(rng, level, AZIMUTH_DEG)
    el = signed_band(rng, level, ELEVATION_DEG)
    dist = signed_band(rng, level, DISTANCE_FRAC)
    fov = signed_band(rng, level, FOVY_DEG)
    return {"azimuth_deg": round(az, 3), "elevation_deg": round(el, 3), "distance_scale": round(1.0 + dist, 4),
            "fovy_change_deg": round(fov, 3), "level": int(level)}


def placement_ok(orbit: Orbit) -> bool:
    """The camera stands inside the studio room, above the table, neither too flat nor looking straight down."""
    x, y, z = orbit.pos_world()
    lo, hi = ELEVATION_LIMITS_DEG
    return bool(lo <= orbit.elevation_deg <= hi and MIN_HEIGHT_M <= z <= FLOOR_Z + WALL_HEIGHT
                and x > BACK_WALL_X + ROOM_MARGIN_M and y > SIDE_WALL_Y + ROOM_MARGIN_M and 0 < orbit.fovy_deg < 150)


def box_corners_world(model: mujoco.MjModel, data: mujoco.MjData, geom_ids, scale: float = 1.0) -> np.ndarray:
    """(8 N, 3) world corners of the geoms' bounding boxes (`model.geom_aabb`, in each geom's frame) [m];
    `scale` < 1: the corners of the box shrunk about its centre (points inside a convex geom)."""
    ids = np.asarray(sorted({int(g) for g in geom_ids}), int)
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    aabb = np.asarray(model.geom_aabb)[ids]  # (N, 6): centre, half sizes
    local = aabb[:, None, :3] + signs[None] * (scale * aabb[:, None, 3:])  # (N, 8, 3)
    R = np.asarray(data.geom_xmat)[ids].reshape(-1, 3, 3)
    world = np.einsum("nij,nkj->nki", R, local) + np.asarray(data.geom_xpos)[ids][:, None]
    return world.reshape(-1, 3)


def in_view(orbit: Orbit, points_world: np.ndarray, height_px: int = 480) -> bool:
    """Every point projects in front of the camera and `IN_VIEW_MARGIN` inside the image (ASPECT wide)."""
    width_px = height_px * ASPECT
    uv, depth = project(points_world, intrinsics(orbit.fovy_deg, width_px, height_px),
                        T_world_cam_look_at(orbit.pos_world(), orbit.lookat_world))
    mx, my = IN_VIEW_MARGIN * width_px, IN_VIEW_MARGIN * height_px
    return bool(np.all(depth > 0) and np.all((uv[:, 0] >= mx) & (uv[:, 0] <= width_px - mx)
                                             & (uv[:, 1] >= my) & (uv[:, 1] <= height_px - my)))


def hidden_points(model: mujoco.MjModel, data: mujoco.MjData, cam_pos_world, points_world,
                       own_geoms) -> int:
    """How many of `points_world` (N, 3) [m] the camera at `cam_pos_world` cannot see: the first drawn
    geom on the segment to the point is hit more than `HIDDEN_TOL_M` before it and is not one of
    `own_geoms` (a point inside the affordance object is seen on its surface)."""
    c = np.asarray(cam_pos_world, np.float64)
    own, geomid, hidden = {int(g) for g in own_geoms}, np.zeros(1, np.int32), 0
    group = np.asarray(DRAWN_GROUPS, np.uint8)
    for p in np.asarray(points_world, np.float64).reshape(-1, 3):
        vec = p - c
        length = float(np.linalg.norm(vec))
        if length <= HIDDEN_TOL_M:
            continue
        x = mujoco.mj_ray(model, data, c, vec, group, 1, -1, geomid)  # hit at c + x vec; -1: none
        if 0 <= x < 1.0 - HIDDEN_TOL_M / length and int(geomid[0]) not in own:
            hidden += 1
    return hidden


def path_points(task, episode) -> np.ndarray:
    """The expert's path as the ground truth draws it (`Expert.trace_world`, (N, 3) [m]); (0, 3) if none."""
    trace = getattr(task.expert_now(episode), "trace_world", None)
    return np.zeros((0, 3)) if trace is None else np.asarray(trace, np.float64).reshape(-1, 3)


def task_object_geoms(task, episode) -> tuple[int, ...]:
    """The geoms of the episode's task objects: every scene object but the distractors and the table."""
    return tuple(sorted({g for o in task.scene_objects(episode) if o.role != "distractor" and o.name != "table"
                         for g in o.geom_ids}))


def apply(task, episode, values: dict, rng: np.random.Generator) -> dict:
    """Moves `episode.camera` by `values` (redrawn from `rng` while a draw does not fit) in the compiled
    model; returns the record: the offsets applied, `redraws`, `in_view`, and the camera's new `pos_m` and
    `fovy_deg`."""
    model, data = episode.model, episode.data
    cid = camera_id(model, episode.camera)
    if int(model.cam_bodyid[cid]) != 0 or int(model.cam_mode[cid]) != int(mujoco.mjtCamLight.mjCAMLIGHT_FIXED):
        raise ValueError(f"perturb.camera: camera {episode.camera!r} is not a fixed worldbody camera")
    base = orbit_of(model.cam_pos[cid], model.cam_quat[cid], float(model.cam_fovy[cid]),
                    camera_view(episode.camera).distance())
    corners = box_corners_world(model, data, task_object_geoms(task, episode))
    own = tuple(task.affordance_for(episode))
    sample = np.vstack([path_points(task, episode), box_corners_world(model, data, own, INNER_SCALE)])
    level = int(values["level"])
    offsets = {k: v for k, v in values.items() if k != "level"}
    hidden_redraws = 0
    for tries in range(1, MAX_TRIES + 1):
        orbit = moved(base, offsets)
        fits = placement_ok(orbit) and in_view(orbit, corners)
        if fits and hidden_points(model, data, orbit.pos_world(), sample, own):
            fits, hidden_redraws = False, hidden_redraws + 1
        if fits or tries == MAX_TRIES:
            break
        offsets = {k: v for k, v in draw(level, rng).items() if k != "level"}
    pos = orbit.pos_world()
    model.cam_pos[cid] = pos
    model.cam_quat[cid] = look_at_quat(pos, orbit.lookat_world)
    model.cam_fovy[cid] = orbit.fovy_deg
    mujoco.mj_forward(model, data)
    return {**offsets, "redraws": tries - 1, "hidden_redraws": hidden_redraws, "in_view": bool(fits),
            "pos_m": [round(float(c), 4) for c in pos], "fovy_deg": round(orbit.fovy_deg, 3)}


AXIS = Axis("camera", EPISODE, LEVELS, draw, apply)
