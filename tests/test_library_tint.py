"""Library objects in a scene: `build(rgba=)` recolours the main material (validated), and the drawn
mesh is in every pass a scene needs — colour, segmentation and the depth that lifts a 2D answer."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim2d3d.library import catalog
from sim2d3d.paths import assets_dir
from sim2d3d.render.renderer import SceneRenderer


def _spec():
    return mujoco.MjSpec.from_file(str(assets_dir() / "tabletop" / "tabletop.xml"))


def _material_rgba(model, geom: str) -> np.ndarray:
    return model.mat_rgba[model.geom_matid[model.geom(geom).id]]


def test_rgba_recolours_a_plain_material():
    spec = _spec()
    catalog.build(spec, "banana", pos=(0.45, 0, 0), rgba=(0.1, 0.2, 0.3))
    model = spec.compile()
    assert np.allclose(_material_rgba(model, "banana/visual0"), (0.1, 0.2, 0.3, 1.0))


def test_rgba_retints_a_texture_and_keeps_its_dark_ratio():
    d = catalog.load("block_red")
    t = catalog.tinted(d, (0.2, 0.6, 0.3, 1))
    params = dict(t.visual[0].material.params)
    assert params["color"] == (0.2, 0.6, 0.3)
    ratio = np.mean(np.asarray(dict(d.visual[0].material.params)["dark"]) / np.asarray(d.visual[0].material.rgba[:3]))
    assert np.allclose(params["dark"], np.clip(np.array([0.2, 0.6, 0.3]) * ratio, 0, 1))
    spec_a, spec_b = _spec(), _spec()
    catalog.build(spec_a, "block_red", pos=(0.45, 0, 0))
    catalog.build(spec_b, "block_red", pos=(0.45, 0, 0), rgba=(0.2, 0.6, 0.3))
    a, b = spec_a.compile(), spec_b.compile()
    assert a.ntex == b.ntex and not np.array_equal(a.tex_data, b.tex_data)  # the texture itself recoloured
    assert a.nbody == b.nbody and np.allclose(a.body_mass, b.body_mass)  # physics untouched


def test_rgba_none_changes_nothing():
    d = catalog.load("bowl_blue")
    spec_a, spec_b = _spec(), _spec()
    catalog.build(spec_a, d, pos=(0.45, 0, 0))
    catalog.build(spec_b, d, pos=(0.45, 0, 0), rgba=None)
    assert np.array_equal(spec_a.compile().tex_data, spec_b.compile().tex_data)


@pytest.mark.parametrize("bad", [(1, 0, 0, 1, 1), (0.5, 2.0, 0), (np.nan, 0, 0), "red", (None, 0, 0), ()])
def test_bad_rgba_is_one_clear_error(bad):
    with pytest.raises(ValueError, match="rgba must be 3 or 4 numbers in"):
        catalog.build(_spec(), "block_red", pos=(0.45, 0, 0), rgba=bad)


def test_library_mesh_is_in_colour_segmentation_and_depth():
    """The lift's depth pass hides the robot's visual group: a library object must not be in that group,
    or a 2D point on it lifts onto the table under it."""
    spec = _spec()
    b = catalog.build(spec, "bowl_wood", pos=(0.5, 0.0, 0))
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    with SceneRenderer(model, 160, 120) as r:
        out = r.render_all(data, "front")  # the pipeline's passes (depth hides the robot's visual geoms)
        drawn = r.render_all(data, "front", rgb=False, seg=False, depth_hide_groups=(3, 4, 5)).depth
    vis = np.isin(out.seg, b.geom_ids(model, "visual"))
    assert vis.sum() > 50  # drawn in segmentation
    assert not np.isin(out.seg, b.geom_ids(model, "collision")).any()  # colliders never drawn
    assert np.allclose(out.depth[vis], drawn[vis], atol=1e-3)  # and in the lift's depth: the mesh, not the table
