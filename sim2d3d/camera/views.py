"""The named viewpoints a scene can be seen from (`camera=NAME`): one place, as data.

Each view is a world-frame camera position, the point it looks at (world z up, no roll) and its
vertical field of view. `front` is the tabletop's authored camera (assets/tabletop/tabletop.xml keeps
it as written, so existing renders stay bit for bit; tests/test_camera_views.py checks the two agree);
the others are added to a scene's spec by `sim2d3d.tasks.scene.add_view` when asked for. `near` is every
scene's default (`Task.camera`): its task objects are largest there (about 2.2x front's pixels) and none
leaves the frame, nor a drawer pulled out or a door swung open to its limit (measured on 10 scenes x 40
seeds). It stands 62 cm above the table and 73 cm in front of the point it looks at, tilted down enough
that the arm's upper links leave the top of the picture and the table's near edge, apron and a front leg
show across its bottom (a photo classifier names the table far more often so), and it is panned 10 cm
towards -y so the cabinets at the left edge stay whole.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from sim2d3d.camera.mujoco_camera import look_at


class CameraView(NamedTuple):
    """A fixed world camera: at `pos`, looking at `lookat` [m], vertical field of view `fovy` [deg]."""

    name: str
    pos: tuple[float, float, float]
    lookat: tuple[float, float, float]
    fovy: float
    about: str

    def xyaxes(self) -> np.ndarray:
        """MJCF `xyaxes` (6,) of the view (camera x right, y up)."""
        return look_at(self.pos, self.lookat)

    def distance(self) -> float:
        """How far the camera is from its look-at point [m]."""
        return float(np.linalg.norm(np.subtract(self.lookat, self.pos)))


def checked(view: CameraView) -> CameraView:
    """`view` if it is a usable camera (finite pose, fovy in (0, 180), not looking straight up or down),
    else a ValueError saying what is wrong."""
    pos, at = np.asarray(view.pos, float), np.asarray(view.lookat, float)
    if not (view.name.isidentifier() and pos.shape == at.shape == (3,) and np.all(np.isfinite([*pos, *at]))):
        raise ValueError(f"camera view {view.name!r}: a name and finite 3D pos / lookat, got {view.pos}, {view.lookat}")
    if not 0 < view.fovy < 180:
        raise ValueError(f"camera view {view.name!r}: fovy must be in (0, 180) degrees, got {view.fovy}")
    view.xyaxes()  # raises when pos == lookat or the view is vertical (no roll reference)
    return view


CAMERA_VIEWS: dict[str, CameraView] = {v.name: checked(v) for v in (
    CameraView("front", (1.45, 0.45, 1.0), (0.3282, -0.0089, 0.2045), 52.0,
               "oblique third-person view across the table, facing the robot (the tabletop's authored camera)"),
    CameraView("near", (1.24, 0.04, 0.62), (0.52, -0.10, -0.05), 53.0,
               "closer third-person view, ~0.99 m from the objects, the table's near edge in view (the default)"),
    CameraView("side", (0.55, 1.0, 0.7), (0.42, 0.0, 0.05), 52.0,
               "side view from the robot's left (+y, where the cabinets face), the robot to the right"),
)}
"""Every named camera; `camera=NAME` picks one (the scene's own, `DEFAULT_CAMERA` unless it declares another, when not given)."""

DEFAULT_CAMERA = "near"
"""The camera a scene is seen from unless it declares its own (`Task.camera`) or `camera=` asks for another."""

CAMERAS = tuple(CAMERA_VIEWS)
"""The valid camera names."""


def camera_view(name: str) -> CameraView:
    """The view called `name`, or a ValueError naming the valid ones."""
    try:
        return CAMERA_VIEWS[name]
    except (KeyError, TypeError):
        raise ValueError(f"camera {name!r} not one of {', '.join(CAMERAS)}") from None
