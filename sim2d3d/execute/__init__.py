"""Execute TCP plans on the simulated Panda: plan types, mink IK, the control loop."""

from sim2d3d.execute.executor import STATUSES, ExecConfig, ExecResult, execute
from sim2d3d.execute.ik import PANDA_JOINT_VEL_LIMITS, IKResult, TcpIK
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
    "PANDA_JOINT_VEL_LIMITS",
    "STATUSES",
    "ExecConfig",
    "ExecResult",
    "IKResult",
    "Plan",
    "TcpIK",
    "Waypoint",
    "execute",
    "mat_to_quat",
    "quat_angle",
    "quat_to_mat",
    "slerp",
    "top_down_quat",
    "wrap_yaw",
]
