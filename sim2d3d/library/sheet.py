"""A contact sheet of the object library: one captioned picture per object, on the tabletop's floor look.

All objects stand in one model, half a metre apart on a plain floor, each drawn by a free camera
aimed at it from the front-right and above (the side a cabinet's +y front and a mug's +x handle face).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sim2d3d.library import catalog

SPACING = 2.0  # [m] between objects: no neighbour in view


def _scene(names) -> tuple[mujoco.MjSpec, list]:
    spec = mujoco.MjSpec()
    spec.visual.headlight.ambient = [0.3, 0.3, 0.3]
    spec.visual.headlight.diffuse = [0.45, 0.45, 0.45]
    spec.visual.global_.offwidth, spec.visual.global_.offheight = 640, 480
    spec.stat.extent, spec.visual.map.znear = 1.0, 0.01  # close-ups: near plane 1 cm, not a share of the grid
    spec.add_texture(name="floor", type=mujoco.mjtTexture.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                     rgb1=[0.62, 0.6, 0.57], rgb2=[0.56, 0.54, 0.51], width=64, height=64)
    mat = spec.add_material(name="floor", texrepeat=[40, 40])
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor"
    cols = max(1, math.ceil(math.sqrt(len(names))))
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[cols * SPACING + 2, cols * SPACING + 2, 0.1],
                            material="floor")
    spec.worldbody.add_light(pos=[0, -2, 6], dir=[0.3, 0.4, -1], diffuse=[0.55, 0.55, 0.55],
                            type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    built = [catalog.build(spec, n, pos=((k % cols) * SPACING, (k // cols) * SPACING, 0.0)) for k, n in enumerate(names)]
    return spec, built


def render_sheet(path=None, names=None, tile: int = 256, cols: int = 6) -> np.ndarray:
    """The sheet as an (H, W, 3) uint8 image (written as a PNG to `path` when given): `names` default
    to every library object, `tile` [px] square per object, `cols` tiles a row."""
    import cv2

    from sim2d3d.camera import FreeCamera
    from sim2d3d.render import SceneRenderer

    names = list(catalog.names() if names is None else names)
    if not names or not (32 <= int(tile) <= 1024) or not (1 <= int(cols) <= 32):
        raise ValueError(f"need objects, tile in [32, 1024] px and cols in [1, 32], got {len(names)}, {tile}, {cols}")
    spec, built = _scene(names)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    tiles = []
    with SceneRenderer(model, width=tile, height=tile) as r:
        for b in built:
            centre = data.xpos[model.body(b.body).id] + [0, 0, 0.45 * b.size[2]]
            reach = max(float(np.linalg.norm(b.size)), 0.06) * 1.25 + 0.05
            eye = centre + reach * np.array([0.55, 0.72, 0.55]) / np.linalg.norm([0.55, 0.72, 0.55])
            img = r.rgb(data, FreeCamera(eye, centre)).copy()
            cv2.rectangle(img, (0, 0), (tile, 18), (25, 25, 25), -1)
            cv2.putText(img, f"{b.object} ({b.category})", (4, 13), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (255, 255, 255), 1,
                        cv2.LINE_AA)
            tiles.append(img)
    cols = min(int(cols), len(tiles))
    tiles += [np.zeros_like(tiles[0])] * (-len(tiles) % cols)
    sheet = np.concatenate([np.concatenate(tiles[i:i + cols], axis=1) for i in range(0, len(tiles), cols)], axis=0)
    if path is not None:
        from sim2d3d.report.overlay import write_png

        write_png(str(path), sheet)
    return sheet
