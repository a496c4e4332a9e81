"""The executor's IKs kept for later plans on the same robot: built once, reset for each plan.

Building a `TcpIK` compiles nothing (the robot-only model is memoised) but still checks the copy
against the scene's TCP, makes mink's configuration, tasks and limits and assembles the QP: about
2.5 ms, which SimReward's workers paid per completion. A `TcpIK` on the robot-only copy holds
nothing of the scene model it was made for beyond what `robot_key` covers: the robot's kinematic
tree in the scene (body, joint and TCP-site placements, qpos addresses, the base's pose) and the
names and constants of `RobotInfo`. `TcpIK.reset` rewrites all the state a plan reads (the
configuration, from the physical state, and the posture target; the frame target is set by every
solve), so a kept IK solves exactly as a fresh one (tests/test_ik_cache.py). An IK that fell back
to the scene model itself is tied to that model and never kept. Per thread: two episodes that run
at once in one process never share an IK.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from typing import Callable, Hashable

import mujoco
import numpy as np

from sim2d3d.execute.ik import TcpIK
from sim2d3d.robot.loader import RobotInfo


def robot_key(model: mujoco.MjModel, info: RobotInfo) -> tuple:
    """What a robot-only `TcpIK` built on `model` depends on, as a hashable key."""
    root = model.body(info.root_body).id
    bodies = np.flatnonzero(model.body_rootid == root)
    joints = np.flatnonzero(np.isin(model.jnt_bodyid, bodies))
    site = model.site(info.tcp_site).id
    names = (*info.arm_joints, *info.finger_joints)
    arrays = (
        model.body_parentid[bodies], model.body_pos[bodies], model.body_quat[bodies],
        model.jnt_type[joints], model.jnt_bodyid[joints], model.jnt_pos[joints], model.jnt_axis[joints],
        model.jnt_qposadr[joints], model.jnt_dofadr[joints], model.jnt_range[joints], model.jnt_limited[joints],
        model.site_bodyid[site], model.site_pos[site], model.site_quat[site],
        np.array([model.joint(n).id for n in names]), np.array([model.nq, model.nv, root]),
    )
    plain = tuple(v for v in info if not isinstance(v, np.ndarray))
    return (plain, np.asarray(info.home_arm_qpos, float).tobytes(),
            b"".join(np.ascontiguousarray(a).tobytes() for a in arrays))


class IKCache:
    """The `size` IKs used last, by (thread, `robot_key`, settings)."""

    def __init__(self, size: int = 8):
        if size < 1:
            raise ValueError(f"IKCache size must be >= 1, got {size}")
        self.size = size
        self.items: OrderedDict = OrderedDict()
        self.hits = self.misses = 0
        self._lock = threading.Lock()  # the entries are per thread; the bookkeeping is shared

    def clear(self) -> None:
        """Forget every kept IK (the next plan builds its own)."""
        with self._lock:
            self.items.clear()

    def get(self, model: mujoco.MjModel, info: RobotInfo, settings: Hashable, make: Callable[[], TcpIK]) -> TcpIK:
        """A kept IK for this robot and `settings` (the IK weights `make` uses), else `make()`."""
        key = (threading.get_ident(), robot_key(model, info), settings)
        with self._lock:
            ik = self.items.pop(key, None)
            self.hits += ik is not None
            self.misses += ik is None
        if ik is None:
            ik = make()
            if ik.on_scene_model:  # bound to this scene model: not for another episode
                return ik
        with self._lock:
            self.items[key] = ik
            while len(self.items) > self.size:
                self.items.popitem(last=False)
        return ik


IKS = IKCache()
"""The process's kept IKs (the executor's default)."""
