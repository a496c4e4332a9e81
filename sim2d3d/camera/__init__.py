"""Camera maths: intrinsics, OpenCV-convention poses of MuJoCo cameras, project / unproject.

Pure functions on numpy arrays (no mujoco import; functions taking ``model`` / ``data`` only read
their attributes). Frames are in the names: ``T_world_cam`` maps camera-frame points to the world,
camera frame in OpenCV convention (x right, y down, z forward). Pixels are continuous coordinates
with pixel centres at ``j + 0.5`` (docs/ARCHITECTURE.md); depth is camera-frame z in metres.
"""

from sim2d3d.camera.mujoco_camera import (
    R_MJCAM_CVCAM,
    CameraRef,
    FreeCamera,
    T_world_cam_from_mujoco,
    T_world_cam_look_at,
    camera_fovy,
    camera_id,
    camera_intrinsics,
    camera_pose,
    free_camera_params,
    look_at,
    look_at_quat,
    quat_from_mat,
)
from sim2d3d.camera.views import CAMERA_VIEWS, CAMERAS, CameraView, camera_view
from sim2d3d.camera.pinhole import (
    fovy_from_intrinsics,
    intersect_plane_z,
    intrinsics,
    invert_transform,
    pixel_grid,
    pixel_rays,
    project,
    unproject,
)

__all__ = [
    "CAMERA_VIEWS",
    "CAMERAS",
    "CameraView",
    "camera_view",
    "R_MJCAM_CVCAM",
    "CameraRef",
    "FreeCamera",
    "T_world_cam_from_mujoco",
    "T_world_cam_look_at",
    "camera_fovy",
    "camera_id",
    "camera_intrinsics",
    "camera_pose",
    "free_camera_params",
    "look_at",
    "look_at_quat",
    "quat_from_mat",
    "fovy_from_intrinsics",
    "intersect_plane_z",
    "intrinsics",
    "invert_transform",
    "pixel_grid",
    "pixel_rays",
    "project",
    "unproject",
]
