"""Execute TCP plans on the simulated Panda: plan types, segment interpolation, mink IK, the servo
step, the reach/stall monitor and the control loop that composes them."""

from sim2d3d.execute.executor import IK_FALLBACK_FLAG, STATUSES, ExecConfig, ExecResult, execute, make_ik
from sim2d3d.execute.ik import PANDA_JOINT_VEL_LIMITS, IKResult, TcpIK
from sim2d3d.execute.interpolate import Pose, Segment, plan_segment
from sim2d3d.execute.monitor import Hold, ReachMonitor
from sim2d3d.execute.plan import (
    HOME_YAW,
    Plan,
    Waypoint,
    mat_to_quat,
    quat_angle,
    quat_to_mat,
    slerp,
    top_down_quat,
    wrap_yaw,
)

__all__ = [
    "HOME_YAW",
    "IK_FALLBACK_FLAG",
    "PANDA_JOINT_VEL_LIMITS",
    "STATUSES",
    "ExecConfig",
    "ExecResult",
    "Hold",
    "IKResult",
    "Plan",
    "Pose",
    "ReachMonitor",
    "Segment",
    "TcpIK",
    "Waypoint",
    "execute",
    "make_ik",
    "mat_to_quat",
    "plan_segment",
    "quat_angle",
    "quat_to_mat",
    "slerp",
    "top_down_quat",
    "wrap_yaw",
]
