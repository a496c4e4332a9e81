"""Robot models (our primitive Panda or menagerie's) and their composition into scenes."""

from sim2d3d.robot.loader import (
    DEFAULT_PREFIX,
    GRIPPER_CLOSED_CTRL,
    GRIPPER_OPEN_CTRL,
    ROBOT_KINDS,
    TCP_OFFSET,
    RobotInfo,
    arm_qpos,
    attach_robot,
    load_robot,
    require_names,
    robot_xml_path,
    set_home,
)
from sim2d3d.robot.look import ROBOT_LOOKS

__all__ = [
    "DEFAULT_PREFIX",
    "GRIPPER_CLOSED_CTRL",
    "GRIPPER_OPEN_CTRL",
    "ROBOT_KINDS",
    "ROBOT_LOOKS",
    "TCP_OFFSET",
    "RobotInfo",
    "arm_qpos",
    "attach_robot",
    "load_robot",
    "require_names",
    "robot_xml_path",
    "set_home",
]
