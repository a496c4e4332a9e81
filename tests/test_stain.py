import mujoco
import numpy as np

from sim2d3d.tasks.stain import StainShape, StainTracker, add_stain


def _model(wiper_z):
    spec = mujoco.MjSpec()
    spec.worldbody.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.5, 0.5, 0.02], pos=[0, 0, -0.02])
    b = spec.worldbody.add_body(name="wiper", pos=[0.0, 0.0, wiper_z])
    b.add_freejoint()
    b.add_geom(name="wiper", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.025, 0.05, 0.015], mass=0.1)
    n = add_stain(spec, StainShape((0.0, 0.0), (0.06, 0.06), wobble=0.0), (0.3, 0.2, 0.1, 1), 0.0)
    m = spec.compile()
    return m, mujoco.MjData(m), n


def test_only_cells_under_the_footprint_vanish_and_only_in_contact():
    m, d, n = _model(0.0145)  # resting 0.5 mm into the table
    mujoco.mj_forward(m, d)
    tr = StainTracker(m, m.geom("wiper").id, m.geom("table").id, margin=0.0)
    assert tr.wiped.size == n and tr.in_contact(d)
    tr.update(d)
    expect = np.all(np.abs(tr.cell_xy) <= [0.025, 0.05], axis=1)  # brute force footprint test
    assert np.array_equal(tr.wiped, expect) and 0 < tr.fraction < 1
    assert np.all(m.geom_rgba[tr.cell_ids[expect], 3] == 0) and np.all(m.geom_rgba[tr.cell_ids[~expect], 3] == 1)

    m2, d2, _ = _model(0.2)  # hovering: nothing is wiped
    mujoco.mj_forward(m2, d2)
    tr2 = StainTracker(m2, m2.geom("wiper").id, m2.geom("table").id)
    tr2.update(d2)
    assert not tr2.in_contact(d2) and tr2.fraction == 0.0


def test_stain_shape_is_seeded_and_inside_its_ellipse():
    s = StainShape((0.5, 0.1), (0.06, 0.08), phases=(0.3, 1.0, 2.0))
    c = s.cell_centers()
    assert len(c) > 50
    r = ((c[:, 0] - 0.5) / 0.06) ** 2 + ((c[:, 1] - 0.1) / 0.08) ** 2
    assert np.all(r <= 1.0 + 1e-9)
    assert np.array_equal(c, StainShape((0.5, 0.1), (0.06, 0.08), phases=(0.3, 1.0, 2.0)).cell_centers())
