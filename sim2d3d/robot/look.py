"""How the project's own Panda is drawn: `plain` (the primitive visual geoms of assets/panda/panda.xml)
or `shells` (smooth link shells made by `sim2d3d.robot.shells`: off-white, slightly glossy links, dark
grey joint rings and caps, a hand with two fingers and their pads).

Only visual geoms change (group 2, no contact, no mass): `apply_look` removes the MJCF's visual geoms
and adds one mesh geom per link and material. Collision geoms, masses, inertias, joints, actuators and
sites stay exactly as the MJCF has them, so the physics and every episode's outcome are the same.
Each part is data: (material, generator, its arguments, where) in the link's own frame (the frames and
joint axes of shared/reference/panda_kinematics.md).
"""

from __future__ import annotations

from functools import lru_cache

import mujoco
import numpy as np

from sim2d3d.library.mesh_assets import add_mesh_asset
from sim2d3d.robot.shells import Mesh, frame_z, lathe, merged, placed, rounded_box, rounded_profile, tube

ROBOT_LOOKS = ("auto", "plain", "shells")
"""The valid `robot.look=` values: `auto` (the default) is `shells` for our Panda and a robot's own
meshes (`plain`) for any other kind; `plain` and `shells` apply to the `ours` robot only."""

VISUAL_GROUP = 2

MATERIALS = {  # name: (rgba, specular, shininess)
    "shell_white": ((0.92, 0.92, 0.9, 1.0), 0.55, 0.6),  # the arm's off-white, slightly glossy
    "shell_dark": ((0.2, 0.2, 0.21, 1.0), 0.3, 0.35),  # joint rings, caps, flange, hand's dark parts
    "shell_black": ((0.07, 0.07, 0.075, 1.0), 0.1, 0.15),  # finger pads (rubber)
}

W, D, B = "shell_white", "shell_dark", "shell_black"
X, Y, Z = (1.0, 0, 0), (0, 1.0, 0), (0, 0, 1.0)
NY, NZ = (0, -1.0, 0), (0, 0, -1.0)


def drum(center, axis, radius, z0, z1, fillet0=0.0, fillet1=0.0, segments=48) -> Mesh:
    """A closed cylinder about `axis` through `center`, from z0 to z1 along it, rims rounded."""
    return placed(lathe(rounded_profile(radius, z0, z1, fillet0, fillet1), segments), center, frame_z(axis))


def profile(center, axis, rz, segments=48) -> Mesh:
    """A lathe of an explicit (r, z) profile about `axis` through `center`."""
    return placed(lathe(rz, segments), center, frame_z(axis))


def cap(center, axis, at, radius, depth=0.006) -> list:
    """A joint cap at distance `at` along `axis`: a dark disc and a white inner disc standing out of it."""
    return [(D, drum(center, axis, radius, at - 0.002, at + depth, 0.0, 0.002)),
            (W, drum(center, axis, 0.62 * radius, at, at + depth + 0.0015, 0.0, 0.0015))]


def seam(center, axis, at, radius) -> tuple:
    """A thin dark ring where two links turn against each other (a joint's gap)."""
    return (D, drum(center, axis, radius, at - 0.004, at + 0.004, 0.001, 0.001))


def _link0():
    base = [(0, 0.0), (0.088, 0.0), (0.088, 0.01), (0.084, 0.03), (0.076, 0.07), (0.069, 0.11), (0.066, 0.13),
            (0.05, 0.1395), (0.0, 0.14)]
    return [(W, profile((0, 0, 0), Z, base)),
            (W, placed(rounded_box((0.06, 0.066, 0.04), 0.4), (-0.085, 0, 0.04))),
            (D, drum((0, 0, 0), Z, 0.09, 0.0, 0.005)),
            (D, placed(rounded_box((0.004, 0.04, 0.022), 0.3), (-0.144, 0, 0.042))),
            seam((0, 0, 0), Z, 0.142, 0.062)]


def _link1():
    column = [(0, -0.19), (0.062, -0.19), (0.064, -0.186), (0.063, -0.12), (0.06, -0.06), (0.05, 0.0), (0, 0.01)]
    return [(W, profile((0, 0, 0), Z, column)),
            (W, drum((0, 0, 0), NY, 0.061, 0.0, 0.1, 0.0, 0.035))]


def _link2():
    return [(W, drum((0, 0, 0), Z, 0.061, 0.0, 0.1, 0.0, 0.035)),
            (W, tube([(0, 0, 0.0), (0, -0.05, 0.0), (0, -0.192, 0)], [0.06, 0.058, 0.057])),
            (W, drum((0, 0, 0), NY, 0.057, 0.1, 0.192))]


def _link3():
    return [seam((0, 0, 0), Z, -0.117, 0.0575),
            (W, drum((0, 0, 0), Z, 0.057, -0.113, -0.05)),
            (W, tube([(0, 0, -0.07), (0, 0, -0.03), (0.04, 0, 0.0), (0.0825, 0, 0.0)], [0.057, 0.057, 0.056, 0.055])),
            (W, drum((0.0825, 0, 0), Y, 0.055, 0.0, 0.1, 0.0, 0.012)),
            *cap((0.0825, 0, 0), Y, 0.1, 0.047)]


def _link4():
    return [(W, drum((0, 0, 0), Z, 0.055, 0.0, 0.1, 0.0, 0.012)),
            *cap((0, 0, 0), Z, 0.1, 0.047),
            (W, tube([(0, 0, 0), (-0.045, 0.04, 0), (-0.0825, 0.085, 0)], [0.054, 0.053, 0.052])),
            (W, drum((-0.0825, 0, 0), Y, 0.052, 0.07, 0.121))]


def _link5():
    """The forearm: a tube from the elbow that turns into a flat ear on +y holding joint 6, whose outer
    face carries the Panda's dark-rimmed oval panel."""
    return [seam((0, 0, 0), Z, -0.259, 0.0525),
            (W, drum((0, 0, 0), Z, 0.05, -0.255, -0.14)),
            (W, tube([(0, 0, -0.17), (0, 0.0, -0.13), (0, 0.045, -0.08)], [0.05, 0.05, 0.048])),
            (W, placed(rounded_box((0.05, 0.03, 0.115), 0.45), (0, 0.078, -0.075))),
            (D, placed(rounded_box((0.046, 0.004, 0.108), 0.55), (0, 0.106, -0.075))),
            (W, placed(rounded_box((0.038, 0.004, 0.098), 0.55), (0, 0.1085, -0.075)))]


def _link6():
    return [(W, drum((0, 0, 0), Z, 0.05, -0.044, 0.045, 0.0, 0.01)),
            *cap((0, 0, 0), Z, 0.045, 0.043),
            (W, tube([(0, 0.0, 0), (0.088, 0.0, 0)], 0.05)),
            (W, drum((0.088, 0, 0), NY, 0.045, 0.0, 0.05))]


def _link7():
    """The flange: a white joint-7 housing with its seam, the dark pilot block, a dark flange ring."""
    return [seam((0, 0, 0), Z, 0.054, 0.0455),
            (W, drum((0, 0, 0), Z, 0.045, 0.058, 0.09, 0.0, 0.006)),
            (D, placed(rounded_box((0.022, 0.022, 0.02), 0.35), (0.042, 0.042, 0.075))),
            (D, drum((0, 0, 0), Z, 0.037, 0.088, 0.107, 0.0, 0.002))]


def _hand():
    return [(W, placed(rounded_box((0.031, 0.104, 0.026), 0.3), (0, 0, 0.029))),
            (D, drum((0, 0, 0), Z, 0.034, -0.004, 0.004)),
            (D, placed(rounded_box((0.026, 0.09, 0.0045), 0.3), (0, 0, 0.0545)))]


def _finger():
    """A Franka Hand finger: a broad root on the slide, a narrower tip, a rubber pad on its inner face."""
    return [(D, placed(rounded_box((0.0105, 0.0078, 0.0135), 0.2), (0, 0.0168, 0.0135))),
            (D, placed(rounded_box((0.0095, 0.0058, 0.0145), 0.2), (0, 0.0148, 0.04))),
            (B, placed(rounded_box((0.0086, 0.0043, 0.0087), 0.18), (0, 0.0056, 0.0445)))]


PARTS = {"link0": _link0, "link1": _link1, "link2": _link2, "link3": _link3, "link4": _link4, "link5": _link5,
         "link6": _link6, "link7": _link7, "hand": _hand, "left_finger": _finger, "right_finger": _finger}
"""Each body's shell parts [(material, Mesh)], in the body's frame."""


@lru_cache(maxsize=1)
def shell_meshes() -> tuple[tuple[str, str, Mesh], ...]:
    """(body, material, mesh) of every shell, one mesh per body and material (built once per process)."""
    out = []
    for body, make in PARTS.items():
        parts = make()
        for mat in MATERIALS:
            meshes = [m for mt, m in parts if mt == mat]
            if meshes:
                m = merged(meshes)
                for a in m:
                    a.setflags(write=False)
                out.append((body, mat, m))
    return tuple(out)


def check_look(look: str) -> str:
    """`look` if it is one of ROBOT_LOOKS, else a ValueError naming them."""
    if look not in ROBOT_LOOKS:
        raise ValueError(f"robot look {look!r} not one of {', '.join(ROBOT_LOOKS)}")
    return look


def resolve_look(kind: str, look: str) -> str:
    """The look `look` means for a robot of `kind`: `auto` is `shells` for `ours`, `plain` otherwise."""
    if check_look(look) == "auto":
        return "shells" if kind == "ours" else "plain"
    return look


def apply_look(spec: mujoco.MjSpec, look: str) -> None:
    """Draws the robot in `spec` (the unattached `ours` Panda) with `look`; `plain` leaves it as it is."""
    if check_look(look) == "plain":
        return
    for geom in [g for g in spec.geoms if g.group == VISUAL_GROUP and g.contype == 0 and g.conaffinity == 0]:
        spec.delete(geom)
    for name, (rgba, specular, shininess) in MATERIALS.items():
        spec.add_material(name=name, rgba=list(rgba), specular=specular, shininess=shininess)
    for body, mat, mesh in shell_meshes():
        mname = f"shell_{body}_{mat.removeprefix('shell_')}"
        add_mesh_asset(spec, mname, mesh, texcoords=False,  # processed once per process (library.mesh_assets)
                       inertia=mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL)  # massless: the cheapest of MuJoCo's
        # mesh inertia computations (half the compile time of the default); the body's own <inertial> rules
        b = spec.body(body)
        if b is None:
            raise ValueError(f"robot has no body {body!r} for its shell")
        b.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mname, material=mat, group=VISUAL_GROUP,
                   contype=0, conaffinity=0, density=0.0)
