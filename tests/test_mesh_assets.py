"""Meshes as content-named MSH assets (sim2d3d.library.mesh_assets): the compiled model is bitwise the one
the vertex lists give, from MuJoCo's asset cache too, and a later compile never sees an earlier mesh."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim2d3d.library import mesh_assets
from sim2d3d.library import meshes as M

# the asset's name: the only model fields an asset changes
NAMED_BY_FILE = {"mesh_pathadr"}


def model_arrays(model: mujoco.MjModel) -> dict[str, bytes]:
    """Every array of `model` (and its names), as bytes."""
    out = {"names": bytes(model.names)}
    for name in dir(model):
        if name.startswith("_") or name in NAMED_BY_FILE:
            continue
        a = getattr(model, name)
        if isinstance(a, np.ndarray):
            out[name] = a.dtype.str.encode() + repr(a.shape).encode() + a.tobytes()
    return out


def assert_same(a: mujoco.MjModel, b: mujoco.MjModel) -> None:
    xa, xb = model_arrays(a), model_arrays(b)
    assert xa.keys() == xb.keys()
    assert [k for k in xa if xa[k] != xb[k]] == []


def scene(mesh, *, as_asset: bool, collide: bool, inertia=None, texcoords: bool = True) -> mujoco.MjSpec:
    """A body holding `mesh` as a visual geom (massless) or a collider, given as an asset or as lists."""
    spec = mujoco.MjSpec()
    if as_asset:
        mesh_assets.add_mesh_asset(spec, "thing", mesh, texcoords=texcoords, inertia=inertia)
    else:
        kw = {} if inertia is None else {"inertia": inertia}
        m = spec.add_mesh(name="thing", uservert=mesh.vertices.ravel().tolist(),
                          userface=mesh.faces.ravel().tolist(), **kw)
        if texcoords:
            m.usertexcoord = mesh.uv.ravel().tolist()
    body = spec.worldbody.add_body(name="b", pos=[0.1, 0.2, 0.3])
    body.add_freejoint()
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.01, 0.01, 0.01], mass=0.1)
    geom = {"contype": 1, "conaffinity": 1, "mass": 0.2} if collide else {"contype": 0, "conaffinity": 0, "density": 0.0}
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname="thing", **geom)
    return spec


BOWL = M.revolve([[0, 0], [0.05, 0], [0.06, 0.04], [0.055, 0.04], [0.045, 0.005], [0, 0.005]], 40)
BLOCK = M.rounded_box([0.03, 0.02, 0.025], 0.004, 3)


@pytest.mark.parametrize("collide", [False, True])
@pytest.mark.parametrize("inertia", [None, mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL])
def test_an_asset_compiles_to_the_model_the_lists_give_first_and_from_the_cache(collide, inertia):
    lists = scene(BOWL, as_asset=False, collide=collide, inertia=inertia).compile()
    for _ in range(2):  # the second compile reads MuJoCo's cached copy of the processed mesh
        assert_same(scene(BOWL, as_asset=True, collide=collide, inertia=inertia).compile(), lists)
    no_uv = scene(BOWL, as_asset=True, collide=collide, inertia=inertia, texcoords=False).compile()
    assert no_uv.nmeshtexcoord == 0
    assert_same(no_uv, scene(BOWL, as_asset=False, collide=collide, inertia=inertia, texcoords=False).compile())


def test_a_mesh_cached_as_a_visual_then_used_as_a_collider_gets_its_hull():
    shifted = M.transform(BLOCK, pos=(0.003, 0.0, 0.0), scale=(1.0, 1.1, 1.0))  # a mesh no other test compiled
    visual = scene(shifted, as_asset=True, collide=False).compile()
    collider = scene(shifted, as_asset=True, collide=True).compile()
    assert visual.mesh_graphadr[0] == -1 and collider.mesh_graphadr[0] >= 0  # the hull, made when needed
    assert_same(collider, scene(shifted, as_asset=False, collide=True).compile())
    assert_same(scene(shifted, as_asset=True, collide=False).compile(), visual)


def test_a_later_mesh_of_the_same_name_is_its_own_not_the_cached_one():
    first = scene(BOWL, as_asset=True, collide=True).compile()
    second = scene(BLOCK, as_asset=True, collide=True).compile()
    assert_same(second, scene(BLOCK, as_asset=False, collide=True).compile())
    assert first.nmeshvert != second.nmeshvert
    spec = mujoco.MjSpec()
    names = {mesh_assets.add_mesh_asset(spec, n, m).file for n, m in (("a", BOWL), ("b", BLOCK), ("c", BOWL))}
    assert len(names) == 2 and len(spec.assets) == 2  # one asset per distinct content


def test_a_task_build_with_mesh_assets_is_bitwise_the_build_with_vertex_lists(monkeypatch):
    from sim2d3d.config import load_config
    from sim2d3d.pipeline import make_task_for
    from sim2d3d.pipeline.observe import build_for
    from sim2d3d.robot import loader

    cfg = load_config(["scene=put_block_on_coaster", "seed=3", "quiet=true"])
    task = make_task_for(cfg)
    cached = [build_for(task, cfg).model for _ in range(2)]
    monkeypatch.setattr(mesh_assets, "MIN_VERTICES", 10 ** 9)  # every mesh as vertex lists, as before
    monkeypatch.setattr(loader, "_LOADED", {})  # the robot's shells too
    lists = build_for(task, cfg).model
    assert lists.nmesh == cached[0].nmesh > 20 and all(lists.mesh_pathadr == -1)
    for model in cached:
        assert_same(model, lists)


def test_a_writable_mesh_changed_in_place_is_written_afresh_a_read_only_one_once():
    mesh = M.Mesh(BLOCK.vertices.copy(), BLOCK.faces.copy(), BLOCK.uv.copy())
    spec = mujoco.MjSpec()
    first = mesh_assets.add_mesh_asset(spec, "a", mesh).file
    mesh.vertices[:, 2] += 0.01  # the same arrays, new contents
    second = mesh_assets.add_mesh_asset(spec, "b", mesh).file
    assert first != second and spec.assets[second] == mesh_assets.msh_bytes(mesh)
    for a in mesh:
        a.flags.writeable = False
    kept = [mesh_assets.add_mesh_asset(mujoco.MjSpec(), "c", mesh).file for _ in range(2)]
    assert kept == [second, second]
