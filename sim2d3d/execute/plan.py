"""TCP plans: the shared `Waypoint` type and small orientation helpers (quaternions are w x y z)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from sim2d3d.rotations import mat_to_quat  # noqa: F401  (re-exported)


class Waypoint(NamedTuple):
    """One TCP target of a plan.

    position: (3,) world position of the TCP [m].
    quat: (4,) TCP orientation, w x y z (tcp z = approach direction, tcp y = finger closing axis).
    gripper: opening in [0, 1] (0 closed, 1 open), commanded when the move towards this waypoint starts.
    speed: max TCP speed on the way here [m/s] (> 0).
    settle: dwell time after reaching it [s] (>= 0).
    stop_force_n: > 0: a contact-terminated move, ended (and held there) as soon as the contact
        force on the hand exceeds it [N] (execute.contact); 0: an ordinary move.
    search_radius_m: > 0 (with stop_force_n): a contact that stops the move short of its goal starts a
        bounded spiral search around it out to this radius [m] (execute.contact.spiral_search); later
        waypoints at the same (x, y) keep the offset found.
    search_step_m: > 0 (with search_radius_m): the search probes a grid this fine [m], first across the
        fingers (execute.contact.wiggle_offsets: a tight hole); 0: the spiral (execute.contact.SEARCH_PATTERN).
    gripper_ramp_s: > 0: the opening is not commanded at the start of the move but, once the waypoint is
        reached, moved linearly from the current command to `gripper` over this time [s] (the fingers
        meet a grasped object slowly: see skills.pick_place.CLOSE_NOTE), then `settle` follows; 0: a step.
    hold_posture: True: at every control step of this waypoint the IK's posture target is its present
        configuration, so the arm's redundancy stays where it is instead of swinging towards home (at up to
        the joint velocity limits, which the arm's actuators cannot follow: the TCP strays 1-2 cm, see
        skills.pick_place.CLOSE_NOTE); the target in force before comes back at the first waypoint that does
        not hold it. False: the posture target stays as it is.
    """

    position: np.ndarray
    quat: np.ndarray
    gripper: float = 1.0
    speed: float = 0.1
    settle: float = 0.0
    stop_force_n: float = 0.0
    search_radius_m: float = 0.0
    search_step_m: float = 0.0
    gripper_ramp_s: float = 0.0
    hold_posture: bool = False


Plan = tuple[Waypoint, ...]


def top_down_quat(yaw_rad: float = 0.0) -> np.ndarray:
    """TCP orientation pointing straight down (tcp z = world -z).

    The finger closing axis (tcp y) is horizontal at angle `yaw_rad` from world +x:
    tcp y = (cos yaw, sin yaw, 0), tcp x = (-sin yaw, cos yaw, 0). yaw and yaw + pi give the same
    grasp (the gripper is symmetric) but different wrist angles; `wrap_yaw` picks the one closer to
    the Panda's home wrist.
    """
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    R = np.array([[-s, c, 0.0], [c, s, 0.0], [0.0, 0.0, -1.0]])  # columns x, y, z of the tcp
    return mat_to_quat(R)


HOME_YAW = 0.0  # closing axis (tcp y) of the Panda home pose is world +x; see `wrap_yaw`


def wrap_yaw(yaw_rad: float, reference: float = HOME_YAW) -> float:
    """Equivalent grasp yaw (yaw + k*pi) closest to `reference`."""
    return float(reference + (yaw_rad - reference + np.pi / 2) % np.pi - np.pi / 2)


def quat_to_mat(q: np.ndarray) -> np.ndarray:
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_angle(q1: np.ndarray, q2: np.ndarray) -> float:
    """Rotation angle [rad] between two unit quaternions (in [0, pi])."""
    d = abs(float(np.dot(q1, q2)) / (np.linalg.norm(q1) * np.linalg.norm(q2)))
    return float(2.0 * np.arccos(min(1.0, d)))


def slerp(q1: np.ndarray, q2: np.ndarray, s: float) -> np.ndarray:
    """Spherical interpolation q1 -> q2 at s in [0, 1] along the shorter arc."""
    q1 = np.asarray(q1, dtype=float) / np.linalg.norm(q1)
    q2 = np.asarray(q2, dtype=float) / np.linalg.norm(q2)
    d = float(np.dot(q1, q2))
    if d < 0:
        q2, d = -q2, -d
    if d > 0.9995:
        q = q1 + s * (q2 - q1)
        return q / np.linalg.norm(q)
    th = np.arccos(d)
    return (np.sin((1 - s) * th) * q1 + np.sin(s * th) * q2) / np.sin(th)
