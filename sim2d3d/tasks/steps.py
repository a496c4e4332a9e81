"""Multi-step tasks: what their experts read from the live simulation state.

A multi-step task (`Task.min_rounds` > 1) is asked for one trace per round with the same
instruction, so its expert plans the next remaining step from the current state, not from the
poses `build` drew: a block is grasped where it lies now, a drawer is pulled on from where it
stands. These helpers read those poses from `episode.data`.
"""

from __future__ import annotations

import numpy as np

import sim2d3d.skills.pick_place as pick_place
from sim2d3d.tasks.base import Episode, Expert


def body_pose(episode: Episode, body: str) -> tuple[np.ndarray, np.ndarray]:
    """A body's world position (3,) [m] and rotation matrix (3, 3) now."""
    m, d = episode.model, episode.data
    b = m.body(body).id
    return d.xpos[b].copy(), d.xmat[b].reshape(3, 3).copy()


def block_grasp(episode: Episode, body: str, half, *, at_com: bool = False) -> pick_place.GraspGeometry:
    """Top-down grasp of a box of half extents `half` (3,) [m] as it lies now: its centre (x, y),
    the yaw of the box axis nearest the horizontal plane, its height along world z and the support
    under it (its lowest point) [m]. For an upright block this is the pose `build` drew. `at_com`:
    the box's centre is the body's centre of mass (a library block, whose origin is its bottom)."""
    pos, R = body_pose(episode, body)
    if at_com:
        pos = episode.data.xipos[episode.model.body(body).id].copy()
    up = int(np.argmax(np.abs(R[2])))  # the box axis nearest world z
    side = R[:, (up + 1) % 3]
    height = 2.0 * float(np.abs(R[2]) @ np.asarray(half, float))
    yaw = float(np.arctan2(side[1], side[0]))
    return pick_place.GraspGeometry(pos[:2], yaw, height, float(pos[2]) - height / 2)


def pick_place_expert(episode: Episode, geom: pick_place.GraspGeometry, release_xy, params: dict) -> Expert:
    """The pick-and-place skill's plan and trace for a grasp and a release point (x, y) [m], no via points."""
    p = pick_place.PickPlaceParams.resolve(params)
    plan, trace = pick_place.pick_place_plan(geom, np.zeros((0, 2)), np.asarray(release_xy, float), p,
                                             retreat_world=episode.robot.retreat_position)
    return Expert(plan=plan, trace_world=trace)


def joint_position(episode: Episode, joint: str) -> float:
    """A 1-dof joint's position now (a slide's opening [m], a hinge's angle [rad])."""
    m = episode.model
    return float(episode.data.qpos[m.jnt_qposadr[m.joint(joint).id]])


def to_body_frame(episode: Episode, body: str, p_world) -> np.ndarray:
    """A world point [m] in a body's frame (e.g. a block's centre in a drawer)."""
    pos, R = body_pose(episode, body)
    return R.T @ (np.asarray(p_world, float) - pos)


def body_point(episode: Episode, body: str, p_local) -> np.ndarray:
    """A point of a body's frame [m] in the world, now."""
    pos, R = body_pose(episode, body)
    return pos + R @ np.asarray(p_local, float)
