"""The library's `button_panel` re-laid for one episode's row of buttons (the press_button scene's panel).

The library object is a three-button panel (its housing, a bezel ring and a legend plate per button,
the domed caps on sprung slides). An episode wants 2-4 buttons in drawn colours, sizes and a housing
finish of its own: `panel_def` derives that object from the library's pieces, moving and scaling them
(the caps' and bezels' revolved profiles scaled radially, the housing stretched along the row), so
every mesh and material still comes from the library file. Buttons run along the panel's local x
(button0 at -x); its front, the legend plates' side, is its local -y.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from sim2d3d.library import catalog, schema

LIBRARY_PANEL = "button_panel"
END_MARGIN_M = 0.01  # housing beyond the outer buttons' centres, each end, past half a spacing
LABEL_GAP_M = 0.008  # legend plates' width: the spacing less this


class PanelLayout(NamedTuple):
    """One episode's panel: cap colours in row order (rgba), button centre spacing, cap radius, housing
    height and depth [m], the housing's material, and the caps' sprung slide (travel [m], stiffness
    [N/m], damping [N s/m], armature [kg], cap mass [kg]) with the cap top `protrusion_m` above the housing."""

    colors_rgba: tuple
    spacing_m: float
    radius_m: float
    height_m: float
    depth_m: float
    housing: schema.Material
    protrusion_m: float
    travel_m: float
    stiffness: float
    damping: float
    armature: float
    cap_mass: float

    def button_x(self) -> np.ndarray:
        """The buttons' centres along the panel's local x [m], button0 first."""
        n = len(self.colors_rgba)
        return (np.arange(n) - (n - 1) / 2) * self.spacing_m

    def length_m(self) -> float:
        """The housing's length along the row [m]."""
        return len(self.colors_rgba) * self.spacing_m + 2 * END_MARGIN_M


class PanelPieces(NamedTuple):
    """The library panel's templates: housing, bezel, legend plate, button (part), and its measures."""

    housing: schema.Visual
    bezel: schema.Visual
    label: schema.Visual
    button: schema.Part
    height_m: float  # the housing's
    depth_m: float
    cap_radius_m: float
    cap_top_m: float  # above the housing's top


def library_pieces(name: str = LIBRARY_PANEL) -> PanelPieces:
    """The templates of library object `name`: its first visual (the housing, a rounded box), its first
    revolved visual (a bezel), its second rounded box (a legend plate) and its first part (a button);
    ValueError when it lacks one."""
    d = catalog.load(name)
    boxes = [v for v in d.visual if v.generator == "rounded_box"]
    rings = [v for v in d.visual if v.generator == "revolve"]
    if len(boxes) < 2 or not rings or not d.parts or d.visual[0] is not boxes[0] or d.parts[0].joint.type != "slide":
        raise ValueError(f"{name!r} is not a button panel (housing, bezel, legend plate, sliding button)")
    cap = np.asarray(d.parts[0].visual[0].args["profile_rz"], float)
    size = boxes[0].args["size"]
    return PanelPieces(boxes[0], rings[0], boxes[1], d.parts[0], float(size[2]), float(size[1]),
                       float(cap[:, 0].max()), float(cap[:, 1].max()))


def _profile(args: dict, r_scale: float, dz: float) -> dict:
    rz = [[round(r * r_scale, 6), round(z + dz, 6)] for r, z in args["profile_rz"]]
    return {**args, "profile_rz": rz}


def panel_def(layout: PanelLayout, name: str = LIBRARY_PANEL) -> schema.ObjectDef:
    """Library object `name` re-laid as `layout` says (module docstring); its parts are button0..button{n-1}."""
    lib, pieces = catalog.load(name), library_pieces(name)
    h, s = layout.height_m, layout.radius_m / pieces.cap_radius_m
    length = layout.length_m()
    housing = pieces.housing._replace(
        args={**pieces.housing.args, "size": [round(length, 6), layout.depth_m, h]},
        pos=(0.0, 0.0, h / 2), material=layout.housing)
    bezel_args = _profile(pieces.bezel.args, s, h - pieces.height_m)
    label_y = pieces.label.pos[1] * layout.depth_m / pieces.depth_m
    label_size = [round(layout.spacing_m - LABEL_GAP_M, 6), *pieces.label.args["size"][1:]]
    label_z = pieces.label.pos[2] - pieces.height_m + h
    xs = layout.button_x()
    bezels = [pieces.bezel._replace(args=bezel_args, pos=(float(x), 0.0, 0.0)) for x in xs]
    labels = [pieces.label._replace(args={**pieces.label.args, "size": label_size}, pos=(float(x), label_y, label_z))
              for x in xs]
    cap = pieces.button.visual[0]
    cap_args = _profile(cap.args, s, layout.protrusion_m - pieces.cap_top_m)
    joint = pieces.button.joint._replace(range=(-layout.travel_m, 0.0), stiffness=layout.stiffness,
                                         damping=layout.damping, armature=layout.armature)
    parts = tuple(pieces.button._replace(
        name=f"button{k}", pos=(float(x), 0.0, h), joint=joint, mass=layout.cap_mass,
        visual=(cap._replace(args=cap_args, material=cap.material._replace(rgba=tuple(rgba))),))
        for k, (x, rgba) in enumerate(zip(xs, layout.colors_rgba)))
    collision = (schema.Collision("box", (length / 2, layout.depth_m / 2, h / 2), (0.0, 0.0, h / 2), (0.0, 0.0, 0.0)),)
    return lib._replace(visual=(housing, *bezels, *labels), collision=collision, parts=parts)
