"""Every library object (one test over every object, as menagerie tests every model): it loads on the
tabletop, rests stably, rebuilds bit for bit, its joints move within their limits, hollow ones hold a
block, graspable ones fit the Panda's fingers."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from sim2d3d.library import catalog, meshes, schema
from sim2d3d.paths import assets_dir
from tests.test_library_meshes import edge_check

NAMES = catalog.names()
PANDA_MAX_OPENING = 0.08  # [m] between the fingers
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def on_table(name: str, drop: float = 0.003, extra=None):
    """The tabletop scene (its physics options) with `name` dropped from `drop` [m] at (0.45, 0)."""
    spec = mujoco.MjSpec.from_file(str(assets_dir() / "tabletop" / "tabletop.xml"))
    built = catalog.build(spec, name, pos=(0.45, 0.0, drop), yaw=0.3)
    if extra is not None:
        extra(spec, built)
    model = spec.compile()
    return model, mujoco.MjData(model), built


def run(model, data, seconds: float):
    for _ in range(int(round(seconds / model.opt.timestep))):
        mujoco.mj_step(model, data)


def test_the_library_has_what_tabletop_tasks_name():
    assert len(NAMES) >= 25
    cats = {catalog.load(n).category for n in NAMES}
    for c in ("bowl", "plate", "mug", "cup", "bottle", "sponge", "towel", "carrot", "lemon", "apple", "banana",
              "can", "box", "block", "tray", "basket", "cabinet", "button panel", "peg", "board"):
        assert c in cats, c
    assert sum(catalog.load(n).category == "bowl" for n in NAMES) >= 2
    parts = {p.category for n in NAMES for p in catalog.load(n).parts}
    assert {"drawer", "door", "button"} <= parts


@pytest.mark.parametrize("name", NAMES)
def test_object_loads_with_named_grouped_geoms(name):
    model, data, b = on_table(name)
    d = catalog.load(name)
    assert b.name == name and b.category == d.category and b.nouns == d.nouns
    ids = set(b.geom_ids(model))
    prefixed = {i for i in range(model.ngeom) if model.geom(i).name.startswith(f"{name}/")}
    assert ids == prefixed and ids  # segmentation finds every geom of the object by its prefix
    for i in b.geom_ids(model, "visual"):
        assert model.geom_group[i] == catalog.VISUAL_GROUP == 1 and model.geom_contype[i] == 0 and model.geom_conaffinity[i] == 0
    for i in b.geom_ids(model, "collision"):
        assert model.geom_group[i] == 3 and model.geom_conaffinity[i] == 1 and model.geom_contype[i] in (1, 2, 4)
    body = model.body(b.body).id
    free = model.body_jntnum[body] == 1 and model.jnt_type[model.body_jntadr[body]] == mujoco.mjtJoint.mjJNT_FREE
    assert free == (d.base == "free")
    if d.base == "free":
        assert model.body_subtreemass[body] == pytest.approx(d.mass, rel=1e-6)
    assert (b.size > 0.005).all() and (b.size < 0.6).all()
    bottom = b.top_z - b.size[2] - 0.003
    assert -1e-3 <= bottom <= 2e-3  # drawn resting on the table, not in it


@pytest.mark.parametrize("name", NAMES)
def test_object_rests_stably_on_the_table(name):
    drop = 0.003 if catalog.load(name).base == "free" else 0.0  # furniture stands where it is put
    model, data, b = on_table(name, drop=drop)
    body = model.body(b.body).id
    run(model, data, 0.5)
    pos0, R0 = data.xpos[body].copy(), data.xmat[body].reshape(3, 3).copy()
    worst = 0.0
    for _ in range(10):
        run(model, data, 0.1)
        worst = min([worst] + [data.contact[i].dist for i in range(data.ncon)])
    R = data.xmat[body].reshape(3, 3)
    assert np.linalg.norm(data.xpos[body] - pos0) < 1e-3  # settled: no drift in the last second
    assert abs(data.xpos[body, 2]) < 1.5e-3  # resting on the table top (bottom at z = 0)
    assert np.linalg.norm(data.xpos[body, :2] - [0.45, 0.0]) < 3e-3
    assert np.degrees(np.arccos(np.clip(R[2, 2], -1, 1))) < 2.0  # upright as built
    assert np.degrees(np.arccos(np.clip((np.trace(R0.T @ R) - 1) / 2, -1, 1))) < 0.5
    assert worst > -2e-3  # no deep penetration
    if model.nv:
        free = 6 if catalog.load(name).base == "free" else 0
        assert np.abs(data.qvel[:free]).max(initial=0) < 0.05
    for p in b.parts:  # moving parts stay shut at rest
        q = data.qpos[model.jnt_qposadr[model.joint(p.joint).id]]
        assert abs(q) < (1e-3 if p.joint_type == "slide" else np.radians(1))


@pytest.mark.parametrize("name", NAMES)
def test_meshes_are_closed_outward_and_rebuild_bit_for_bit(name):
    d = catalog.load(name)
    a = catalog.object_meshes(name)
    b = [schema.mesh_of(v, cached=False) for v in (*d.visual, *(v for p in d.parts for v in p.visual)) if v.generator]
    assert [meshes.digest(m) for m in a] == [meshes.digest(m) for m in b] and a  # made afresh: the same bytes
    for m in a:
        assert edge_check(m) == (True, True) and meshes.signed_volume(m) > 0
    m1, _, _ = on_table(name)
    m2, _, _ = on_table(name)
    assert m1.mesh_vert.tobytes() == m2.mesh_vert.tobytes() and m1.mesh_face.tobytes() == m2.mesh_face.tobytes()


def test_another_process_rebuilds_the_same_bytes():
    code = ("import json; from sim2d3d.library import catalog, meshes; "
            "print(json.dumps({n: [meshes.digest(m) for m in catalog.object_meshes(n)] for n in catalog.names()}))")
    env = {**os.environ, "PYTHONPATH": ROOT, "PYTHONHASHSEED": "123"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=300, check=True)
    here = {n: [meshes.digest(m) for m in catalog.object_meshes(n)] for n in NAMES}
    assert json.loads(out.stdout.strip().splitlines()[-1]) == here


ARTICULATED = [n for n in NAMES if catalog.load(n).parts]


@pytest.mark.parametrize("name", ARTICULATED)
def test_parts_move_along_their_joints_within_limits(name):
    model, data, b = on_table(name, drop=0.0)
    for p in b.parts:
        j = model.joint(p.joint).id
        qa, da = model.jnt_qposadr[j], model.jnt_dofadr[j]
        lo, hi = p.range
        push = 20.0 if p.joint_type == "slide" else 3.0  # [N] or [N m]
        for target, f in ((hi, push), (lo, -push)):
            data.qfrc_applied[:] = 0
            data.qfrc_applied[da] = f
            run(model, data, 1.5)
            q = data.qpos[qa]
            assert lo - 2e-3 <= q <= hi + 2e-3
            assert abs(q - target) < 0.1 * (hi - lo), (p.name, q, target)
        data.qfrc_applied[:] = 0
        if model.jnt_stiffness[j] > 0:  # a spring (a button) brings it back on release
            data.qpos[qa] = lo
            run(model, data, 0.5)
            assert abs(data.qpos[qa]) < 0.001


CONTAINERS = [n for n in NAMES if catalog.load(n).container is not None]


@pytest.mark.parametrize("name", CONTAINERS)
def test_hollow_objects_hold_a_block(name):
    d = catalog.load(name)
    half = min(0.01, 0.6 * min(d.container.half))

    def add_cube(spec, b):
        body = spec.worldbody.add_body(name="cube", pos=(b.container + [0, 0, half + 0.02]).tolist())
        body.add_freejoint()
        body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[half] * 3, mass=0.02, condim=4)

    model, data, b = on_table(name, drop=0.0, extra=add_cube)
    run(model, data, 1.5)
    cube = data.xpos[model.body("cube").id]
    R = data.xmat[model.body(b.body).id].reshape(3, 3)
    local = R.T @ (cube - data.xpos[model.body(b.body).id])
    assert np.all(np.abs(local[:2] - d.container.floor[:2]) <= np.asarray(d.container.half) + 0.01)
    assert d.container.floor[2] - 2e-3 <= local[2] - half <= b.size[2]  # on its inside floor, below the rim
    assert np.linalg.norm(data.qvel[-6:-3]) < 0.01


def surface_points(m: meshes.Mesh, step: float = 0.003) -> np.ndarray:
    """Points spread over every triangle (a barycentric grid, about `step` [m] apart), not just its corners."""
    edges = np.linalg.norm(m.vertices[m.faces] - m.vertices[m.faces[:, [1, 2, 0]]], axis=-1)
    n = int(np.clip(np.ceil(edges.max() / step), 2, 80))
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    keep = i + j <= n
    w = np.stack([i[keep], j[keep], n - i[keep] - j[keep]], -1) / n
    return np.einsum("kc,fcd->fkd", w, m.vertices[m.faces]).reshape(-1, 3)


GRASPABLE = [n for n in NAMES if catalog.load(n).grasp is not None]


@pytest.mark.parametrize("name", GRASPABLE)
def test_graspable_objects_fit_the_gripper(name):
    g = catalog.load(name).grasp
    axis = np.asarray(g.axis) / np.linalg.norm(g.axis)
    across = np.array([-axis[1], axis[0], 0.0])
    d = catalog.load(name)
    pts = np.vstack([surface_points(meshes.transform(m, v.pos, v.euler)) for v, m in
                     zip([v for v in d.visual if v.generator], catalog.object_meshes(name))])
    rel = pts - np.asarray(g.point)
    pad = (np.abs(rel[:, 2]) < 0.012) & (np.abs(rel @ across) < 0.012)  # what a finger pad closes on
    assert pad.sum() >= 4
    width = np.ptp(rel[pad] @ axis)
    assert width < PANDA_MAX_OPENING - 0.004
    assert g.width == pytest.approx(width, abs=0.005)  # the file says what the mesh is
    assert g.width < PANDA_MAX_OPENING
    model, data, b = on_table(name)
    assert abs(b.grasp.axis[2]) < 1e-12 and np.linalg.norm(b.grasp.axis) == pytest.approx(1.0)
    assert 0.0 < b.grasp.point[2] < b.top_z


def test_listing_and_cli():
    rows = catalog.listing()
    assert [r[0] for r in rows] == list(NAMES)
    env = {**os.environ, "PYTHONPATH": ROOT}
    out = subprocess.run([sys.executable, "-m", "sim2d3d.library"], capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0 and all(n in out.stdout for n in NAMES) and "bowl" in out.stdout
    for bad in (["colour=red"], ["tile=abc"], ["tile=5"], ["sheet"], ["sheet="], ["sheet=/proc/nope/x.png"],
                ["shet=a.png"], ["cols=0"]):
        out = subprocess.run([sys.executable, "-m", "sim2d3d.library", *bad], capture_output=True, text=True,
                             env=env, timeout=120)
        assert out.returncode == 2 and out.stderr.count("\n") == 1 and out.stderr.startswith("error:"), (bad, out.stderr)
        assert "Traceback" not in out.stderr
    out = subprocess.run([sys.executable, "-m", "sim2d3d.library", "shet=a.png"], capture_output=True, text=True,
                         env=env, timeout=120)
    assert "did you mean sheet=" in out.stderr


def test_build_rejects_bad_arguments():
    spec = mujoco.MjSpec()
    with pytest.raises(ValueError, match="unknown library object"):
        catalog.build(spec, "unicorn")
    with pytest.raises(ValueError, match="pos"):
        catalog.build(spec, "bowl_blue", pos=(0, 0, np.nan))
    with pytest.raises(ValueError, match="name"):
        catalog.build(spec, "bowl_blue", name="a/b")
    catalog.build(spec, "bowl_blue", name="b1")
    with pytest.raises(ValueError, match="already"):
        catalog.build(spec, "bowl_blue", name="b1")
    two = catalog.build(spec, "bowl_blue", name="b2", pos=(0.3, 0.2, 0.0), yaw=np.pi / 2)
    model = spec.compile()
    assert model.body("b2").pos == pytest.approx([0.3, 0.2, 0.0]) and len(two.geom_ids(model)) > 2


def test_names_follows_the_folder_as_objects_are_added(tmp_path, monkeypatch):
    """The cached listing sees a new object folder, and a folder whose object.yaml comes later."""
    monkeypatch.setattr(catalog, "objects_dir", lambda: tmp_path)
    (tmp_path / "a").mkdir()
    (tmp_path / "a" / "object.yaml").write_text("x")
    assert catalog.names() == ("a",) == catalog.names()
    (tmp_path / "b").mkdir()  # being written: its object.yaml not there yet
    assert catalog.names() == ("a",)
    (tmp_path / "b" / "object.yaml").write_text("x")
    assert catalog.names() == ("a", "b")
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "object.yaml").write_text("x")
    assert catalog.names() == ("a", "b", "c")
    assert sorted(p.parent.name for p in tmp_path.glob("*/object.yaml")) == list(catalog.names())
