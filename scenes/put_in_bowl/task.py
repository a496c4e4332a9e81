"""put_in_bowl: "Put the {color} block in the bowl".

One bowl (a floor disc and outward-tilted wall boxes: MuJoCo has no hollow solids) and several
blocks of distinct palette colours; the instruction's colour picks the block. The skill lifts the
block over the rim and releases it with its bottom `release_above_rim_m` above the rim.
Success: the block's centre within the bowl's floor radius (xy), below the rim top, and released.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

import sim2d3d.skills.pick_place as pick_place
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Episode, Expert, Outcome, Task, rng_for
from sim2d3d.tasks.distractors import Keepout, add_distractors, segment_keepouts
from sim2d3d.tasks.scene import compose_with_robot, jitter_camera, jitter_lights

HERE = Path(__file__).resolve().parent
G = mujoco.mjtGeom


@dataclass(frozen=True)
class PutInBowlConfig:
    """Randomization ranges (uniform, [m] / [rad]) and success thresholds of put_in_bowl."""

    instruction: str = "Put the {color} block in the bowl"
    colors: tuple[str, ...] = ("yellow", "blue", "green", "red", "orange", "purple", "pink", "cyan")
    bowl_rgba: tuple[tuple[float, float, float, float], ...] = (
        (0.92, 0.92, 0.9, 1), (0.55, 0.42, 0.3, 1), (0.35, 0.38, 0.42, 1))  # white, wood, slate
    block_half: tuple[float, float] = (0.02, 0.024)  # across the fingers
    block_half_height: tuple[float, float] = (0.019, 0.023)
    block_mass: float = 0.07
    block_x: tuple[float, float] = (0.38, 0.5)
    block_abs_y: tuple[float, float] = (0.15, 0.25)  # side (sign of y) drawn at random
    block_yaw: tuple[float, float] = (-0.6, 0.6)
    bowl_x: tuple[float, float] = (0.47, 0.6)
    bowl_y: tuple[float, float] = (0.0, 0.12)  # on the side opposite the block
    bowl_radius: tuple[float, float] = (0.055, 0.062)  # rim radius
    bowl_height: float = 0.04
    n_decoy_blocks: int = 2
    release_above_rim_m: float = 0.02
    horizon_s: float = 30.0
    n_distractors: int = 1
    camera_jitter: bool = False


def add_bowl(spec, name: str, xy, rgba, radius: float, height: float, n: int = 14) -> float:
    """A static bowl: floor disc and `n` outward-tilted wall boxes; returns the floor radius [m]."""
    body = spec.worldbody.add_body(name=name, pos=[*xy, TABLE_TOP_Z])
    r_floor = radius * 0.75
    body.add_geom(name=f"{name}_floor", type=G.mjGEOM_CYLINDER, size=[r_floor, 0.004, 0], pos=[0, 0, 0.004],
                  rgba=list(rgba), group=0)
    tilt, t = 0.35, 0.005
    wall_len = height / np.cos(tilt)
    for k in range(n):
        a = 2 * np.pi * k / n
        rc = r_floor + 0.5 * wall_len * np.sin(tilt) + t
        qa = np.array([np.cos(a / 2), 0, 0, np.sin(a / 2)])
        qt = np.array([np.cos(tilt / 2), 0, -np.sin(tilt / 2), 0])  # tilt outwards
        q = np.zeros(4)
        mujoco.mju_mulQuat(q, qa, qt)
        body.add_geom(name=f"{name}_wall{k}", type=G.mjGEOM_BOX, quat=q.tolist(),
                      size=[t, (rc + 0.01) * np.tan(np.pi / n) + 0.002, wall_len / 2],
                      pos=[rc * np.cos(a), rc * np.sin(a), height / 2 + 0.004], rgba=list(rgba), group=0)
    return r_floor


def add_block(spec, name: str, xy, yaw: float, half, rgba, mass: float) -> None:
    body = spec.worldbody.add_body(name=name, pos=[*xy, TABLE_TOP_Z + half[2]],
                                   quat=[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)])
    body.add_freejoint(name=f"{name}_free")
    body.add_geom(name=name, type=G.mjGEOM_BOX, size=list(half), rgba=list(rgba), mass=mass,
                  friction=[1.0, 0.01, 0.001], condim=4, group=0)


def touches_robot(model, data, body_id: int, robot_root_body: str) -> bool:
    """Whether any geom of `body_id` touches a geom of the robot's kinematic tree."""
    root = model.body(robot_root_body).rootid[0]
    for k in range(data.ncon):
        b1, b2 = model.geom_bodyid[data.contact[k].geom1], model.geom_bodyid[data.contact[k].geom2]
        if body_id in (b1, b2) and model.body_rootid[b2 if b1 == body_id else b1] == root:
            return True
    return False


class PutInBowl(Task):
    name = "put_in_bowl"
    skill = "pick_place"
    camera = "front"

    def __init__(self, config: PutInBowlConfig | None = None):
        self.config = config or PutInBowlConfig()

    @property
    def horizon_s(self) -> float:
        return self.config.horizon_s

    def build(self, seed: int, robot_kind: str = "ours", robot_path: str | None = None) -> Episode:
        c = self.config
        rng = rng_for(self.name, seed)
        u = lambda lo_hi: float(rng.uniform(*lo_hi))  # noqa: E731
        colors = palette.pick(rng, c.colors, k=1 + c.n_decoy_blocks)
        side = 1.0 if rng.random() < 0.5 else -1.0
        half = np.array([u(c.block_half), u(c.block_half), u(c.block_half_height)])
        block_xy = np.array([u(c.block_x), side * u(c.block_abs_y)])
        block_yaw = u(c.block_yaw)
        bowl_xy = np.array([u(c.bowl_x), -side * u(c.bowl_y)])
        bowl_r = u(c.bowl_radius)
        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        add_block(spec, "block", block_xy, block_yaw, half, palette.rgba(colors[0]), c.block_mass)
        r_floor = add_bowl(spec, "bowl", bowl_xy, c.bowl_rgba[int(rng.integers(len(c.bowl_rgba)))],
                           bowl_r, c.bowl_height)
        keep = [Keepout(*block_xy, 0.09), Keepout(*bowl_xy, bowl_r + 0.06)]
        keep += segment_keepouts(block_xy, bowl_xy, 0.07)
        decoys = []
        for k, col in enumerate(colors[1:]):  # decoy blocks: same shape, other colours
            for _ in range(200):
                xy = np.array([u((0.33, 0.66)), u((-0.3, 0.3))])
                if all(np.hypot(*(xy - [o.x, o.y])) > o.radius + 0.035 for o in keep):
                    break
            else:
                continue
            dh = np.array([u(c.block_half), u(c.block_half), u(c.block_half_height)])
            add_block(spec, f"decoy_block{k}", xy, u((-0.8, 0.8)), dh, palette.rgba(col), c.block_mass)
            keep.append(Keepout(*xy, 0.04))
            decoys.append({"color": col, "xy": xy.round(4).tolist()})
        distractors = add_distractors(spec, rng, keep, n=c.n_distractors, exclude_colors=tuple(colors))
        jitter_lights(spec, rng)
        if c.camera_jitter:
            jitter_camera(spec, self.camera, rng)
        model, data, robot = compose_with_robot(spec, robot_kind, robot_path)
        return Episode(
            task_name=self.name, seed=seed, instruction=c.instruction.format(color=colors[0]),
            model=model, data=data, robot=robot, camera=self.camera,
            affordance_geom_ids=(model.geom("block").id,), attributes={"color": colors[0]},
            state={"block_half": half, "block_xy": block_xy, "block_yaw": block_yaw, "bowl_xy": bowl_xy,
                   "bowl_radius": bowl_r, "bowl_floor_radius": r_floor, "decoys": decoys,
                   "distractors": distractors},
        )

    def skill_params(self, episode: Episode) -> dict:
        c = self.config  # the rim height is a constant of the scene, not per-episode state
        return {"mode": "place", "place_height_m": c.bowl_height + c.release_above_rim_m, "grasp_height_frac": 0.4}

    def expert(self, episode: Episode) -> Expert:
        s = episode.state
        geom = pick_place.GraspGeometry(s["block_xy"], s["block_yaw"], 2 * float(s["block_half"][2]), TABLE_TOP_Z)
        p = pick_place.PickPlaceParams(**self.skill_params(episode))
        plan, trace = pick_place.pick_place_plan(geom, np.zeros((0, 2)), s["bowl_xy"], p)
        return Expert(plan=plan, trace_world=trace)

    def evaluate(self, episode: Episode) -> Outcome:
        s, m, d = episode.state, episode.model, episode.data
        bid = m.body("block").id
        pos = d.xpos[bid]
        dist = float(np.hypot(*(pos[:2] - s["bowl_xy"])))
        inside = dist <= s["bowl_floor_radius"] and pos[2] < TABLE_TOP_Z + self.config.bowl_height
        released = not touches_robot(m, d, bid, episode.robot.root_body)
        start = float(np.hypot(*(s["block_xy"] - s["bowl_xy"])))
        progress = 1.0 if inside else float(np.clip((start - dist) / max(start - s["bowl_floor_radius"], 1e-6), 0, 1))
        return Outcome(success=bool(inside and released), progress=progress,
                       details={"dist_to_bowl_centre_m": round(dist, 4), "block_z_m": round(float(pos[2]), 4),
                                "released": released})


TASK = PutInBowl
