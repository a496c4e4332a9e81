"""Scene assembly helpers shared by tasks: robot composition, light and camera jitter."""

from __future__ import annotations

import mujoco
import numpy as np

from sim2d3d import robot as robot_lib
from sim2d3d.camera.mujoco_camera import look_at_quat
from sim2d3d.camera.views import camera_view

ROBOT_BASE_POS = (0.0, 0.0, 0.0)
"""Where the robot base sits on the table [m] (world frame)."""


def compose_with_robot(spec: mujoco.MjSpec, kind: str = "ours", path: str | None = None, look: str = "auto",
                       style: str = "flat", seed: int = 0):
    """Attaches the robot (drawn with `look`), dresses the scene in render `style` for `seed`
    (sim2d3d.library.look: visual only, added last so no id moves), compiles, and returns
    (model, data, RobotInfo) at the home pose."""
    from sim2d3d.library.look import apply_style

    robot_spec, info = robot_lib.load_robot(kind, path, look=look)
    info = robot_lib.attach_robot(spec, robot_spec, info, pos=ROBOT_BASE_POS)
    apply_style(spec, style, seed)
    model = spec.compile()
    data = mujoco.MjData(model)
    robot_lib.set_home(model, data, info)
    mujoco.mj_forward(model, data)
    return model, data, info


def jitter_lights(spec: mujoco.MjSpec, rng: np.random.Generator, scale: float = 0.2) -> None:
    """Randomizes light intensity (±scale) and position (±0.2 m) of every light in the scene."""
    for light in spec.lights:
        light.diffuse = np.clip(np.asarray(light.diffuse) * (1 + rng.uniform(-scale, scale)), 0, 1)
        light.pos = np.asarray(light.pos) + rng.uniform(-0.2, 0.2, 3)


def jitter_camera(spec: mujoco.MjSpec, name: str, rng: np.random.Generator, pos_m: float = 0.02) -> None:
    """Moves the named camera by up to `pos_m` per axis (a small viewpoint change)."""
    cam = spec.camera(name)
    cam.pos = np.asarray(cam.pos) + rng.uniform(-pos_m, pos_m, 3)


def add_view(spec: mujoco.MjSpec, name: str) -> None:
    """Adds the named camera of `sim2d3d.camera.views` to the scene's worldbody, unless the scene already
    has a camera of that name (the tabletop's authored `front`). An unknown name: ValueError naming the valid ones."""
    view = camera_view(name)
    if spec.camera(name) is not None:
        return
    spec.worldbody.add_camera(name=name, pos=list(view.pos), quat=list(look_at_quat(view.pos, view.lookat)),
                              fovy=view.fovy, mode=mujoco.mjtCamLight.mjCAMLIGHT_FIXED)
