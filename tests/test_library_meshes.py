"""Mesh generators: watertight where closed, outward normals, texture coordinates, bit-for-bit determinism,
one clear error per bad argument, and meshes MuJoCo accepts."""

from __future__ import annotations

import numpy as np
import pytest

from sim2d3d.library import meshes as M


def edge_check(mesh: M.Mesh) -> tuple[bool, bool]:
    """(watertight, consistently wound) after merging vertices that share a position exactly:
    every directed edge appears once and its reverse once; no face collapses to a line."""
    _, key = np.unique(mesh.vertices, axis=0, return_inverse=True)
    f = key.ravel()[mesh.faces]
    if (f[:, 0] == f[:, 1]).any() or (f[:, 1] == f[:, 2]).any() or (f[:, 0] == f[:, 2]).any():
        return False, False
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    directed, counts = np.unique(e, axis=0, return_counts=True)
    und = np.unique(np.sort(e, axis=1), axis=0, return_counts=True)[1]
    watertight = bool((und == 2).all())
    consistent = bool((counts == 1).all()) and watertight
    return watertight, consistent


def rounded_box_volume(a, b, c, r):
    """Exact volume of a box with edges and corners rounded by r."""
    x, y, z = a - 2 * r, b - 2 * r, c - 2 * r
    return x * y * z + 2 * r * (x * y + y * z + x * z) + np.pi * r ** 2 * (x + y + z) + 4 / 3 * np.pi * r ** 3


SPHERE = [[0.05 * np.sin(t), -0.05 * np.cos(t)] for t in np.linspace(0, np.pi, 17)]
CLOSED = {
    "cylinder": (lambda: M.revolve([[0, 0], [0.03, 0], [0.03, 0.1], [0, 0.1]], 32), np.pi * 0.03 ** 2 * 0.1, 0.01),
    "cylinder_clockwise": (lambda: M.revolve([[0, 0.1], [0.03, 0.1], [0.03, 0], [0, 0]], 32), np.pi * 0.03 ** 2 * 0.1, 0.01),
    "sphere": (lambda: M.revolve(SPHERE, 48), 4 / 3 * np.pi * 0.05 ** 3, 0.02),
    "bowl": (lambda: M.revolve([[0, 0], [0.03, 0], [0.06, 0.05], [0.055, 0.05], [0.027, 0.005], [0, 0.005]], 48), None, 0),
    "ring": (lambda: M.revolve([[0.02, 0], [0.03, 0], [0.03, 0.01], [0.02, 0.01], [0.02, 0]], 64),
             np.pi * (0.03 ** 2 - 0.02 ** 2) * 0.01, 0.01),
    "prism": (lambda: M.extrude([[0, 0], [0.1, 0], [0.1, 0.05], [0, 0.05]], 0.03), 0.1 * 0.05 * 0.03, 1e-9),
    "prism_clockwise": (lambda: M.extrude([[0, 0], [0, 0.05], [0.1, 0.05], [0.1, 0]], 0.03), 0.1 * 0.05 * 0.03, 1e-9),
    "bevelled": (lambda: M.extrude([[0, 0], [0.1, 0], [0.1, 0.05], [0, 0.05]], 0.03, bevel=0.005), 0.1 * 0.05 * 0.03, 0.05),
    "arch": (lambda: M.extrude([[0, 0], [0.02, 0], [0.02, 0.02], [0.04, 0.02], [0.04, 0], [0.06, 0], [0.06, 0.04],
                                [0, 0.04]], 0.03), (0.06 * 0.04 - 0.02 * 0.02) * 0.03, 1e-9),
    "tube": (lambda: M.loft([[0, 0, 0], [0, 0, 0.05], [0.02, 0, 0.1]], [0.01, 0.012, 0.01], 12), None, 0),
    "cone": (lambda: M.loft([[0, 0, 0], [0, 0, 0.1]], [0.01, 0.0], 64), np.pi * 0.01 ** 2 * 0.1 / 3, 0.01),
    "spindle": (lambda: M.loft([[0, 0, 0], [0, 0, 0.05], [0.02, 0, 0.1]], [0.0, 0.012, 0.0], 6, aspect=1.5), None, 0),
    "rounded_box": (lambda: M.rounded_box([0.1, 0.06, 0.04], 0.01, 8), rounded_box_volume(0.1, 0.06, 0.04, 0.01), 0.005),
    "sharp_box": (lambda: M.rounded_box([0.1, 0.06, 0.04], 0.0), 0.1 * 0.06 * 0.04, 1e-9),
    "thin_box": (lambda: M.rounded_box([0.1, 0.06, 0.02], 0.01, 3), None, 0),
}


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_closed_meshes_are_watertight_outward_and_bounded(name):
    make, volume, rtol = CLOSED[name]
    m = make()
    assert m.vertices.dtype == np.float64 and m.vertices.shape[1] == 3
    assert m.faces.dtype == np.int32 and m.faces.shape[1] == 3 and m.faces.min() >= 0
    assert m.faces.max() < len(m.vertices) and m.uv.shape == (len(m.vertices), 2)
    assert np.isfinite(m.uv).all() and m.uv.min() >= -1e-9 and m.uv.max() <= 1 + 1e-9
    assert edge_check(m) == (True, True)
    assert M.signed_volume(m) > 0  # wound outwards
    if volume is not None:
        assert M.signed_volume(m) == pytest.approx(volume, rel=rtol)


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_trimesh_agrees(name):
    trimesh = pytest.importorskip("trimesh")  # in the test extra; the core install does not need it
    m = CLOSED[name][0]()
    t = trimesh.Trimesh(m.vertices, m.faces, process=True)
    assert t.is_watertight and t.is_winding_consistent and t.is_volume
    assert t.volume == pytest.approx(M.signed_volume(m), rel=1e-9)


def test_outward_normals_point_away_from_the_axis():
    m = M.revolve([[0, 0], [0.03, 0], [0.03, 0.1], [0, 0.1]], 16)
    p = m.vertices[m.faces]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    c = p.mean(1)
    side = np.abs(n[:, 2]) < 1e-12
    assert (np.einsum("ij,ij->i", n[side, :2], c[side, :2]) > 0).all()  # walls face out
    assert (n[c[:, 2] > 0.099, 2] > 0).all() and (n[c[:, 2] < 1e-3, 2] < 0).all()  # top up, bottom down


def test_generators_are_deterministic_bit_for_bit():
    for make, _, _ in CLOSED.values():
        a, b = make(), make()
        assert M.digest(a) == M.digest(b)
        assert all(x.tobytes() == y.tobytes() for x, y in zip(a, b))


def test_open_profile_is_allowed_and_faces_out():
    m = M.revolve([[0.03, 0], [0.03, 0.1]], 16)  # a bare wall, not closed
    assert edge_check(m)[0] is False
    p = m.vertices[m.faces]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    assert (np.einsum("ij,ij->i", n[:, :2], p.mean(1)[:, :2]) > 0).all()


def test_transform_and_merge():
    box = M.rounded_box([0.02, 0.02, 0.02], 0.002, 2)
    moved = M.transform(box, pos=(1, 0, 0), euler_deg=(0, 0, 90))
    assert moved.vertices.mean(0) == pytest.approx([1, 0, 0], abs=1e-12)
    both = M.merge(box, moved)
    assert len(both.vertices) == 2 * len(box.vertices)
    assert M.signed_volume(both) == pytest.approx(2 * M.signed_volume(box))
    mirrored = M.transform(box, scale=(-1, 1, 1))
    assert M.signed_volume(mirrored) == pytest.approx(M.signed_volume(box))  # stays outward
    assert M.rotation((0, 0, 90)) @ np.array([1, 0, 0]) == pytest.approx([0, 1, 0])


BAD = [
    (lambda: M.revolve([[0, 0], [0.03, 0]], 2), "segments"),
    (lambda: M.revolve([[0, 0], [0.03, 0]], 10_000), "segments"),
    (lambda: M.revolve([[0, 0], [0.03, 0]], 8.5), "segments"),
    (lambda: M.revolve([[0, 0], [-0.03, 0], [0, 1]], 8), "r must be >= 0"),
    (lambda: M.revolve([[0.01, 0], [0, 0.5], [0.01, 1]], 8), "axis"),
    (lambda: M.revolve([[0, 0], [0.01, 0], [0.01, 0], [0, 1]], 8), "differ"),
    (lambda: M.extrude([[0, 0], [1, 0], [1, 1], [0.5, -0.5], [0, 1]], 0.1), "simple polygon"),
    (lambda: M.extrude(np.random.default_rng(0).random((600, 2)), 0.1), "at most"),
    (lambda: M.revolve([[0, 0], [np.nan, 0]], 8), "finite"),
    (lambda: M.revolve([[0, 0, 0]], 8), "points"),
    (lambda: M.revolve(np.zeros((5000, 2)), 8), "points"),
    (lambda: M.extrude([[0, 0], [1, 1], [1, 0], [0, 1]], 0.1), "simple polygon"),
    (lambda: M.extrude([[0, 0], [0.1, 0], [0, 0.1]], 0.0), "height"),
    (lambda: M.extrude([[0, 0], [0.1, 0], [0, 0.1]], 0.1, bevel=0.06), "bevel"),
    (lambda: M.extrude([[0, 0], [0.01, 0], [0, 0.01]], 0.1, bevel=0.02), "bevel"),
    (lambda: M.extrude([[0, 0], [0.1, 0], [0, 0.1]], 0.1, bevel=0.01, bevel_segments=0), "bevel_segments"),
    (lambda: M.loft([[0, 0, 0], [0, 0, 1]], [0.1], 8), "radii"),
    (lambda: M.loft([[0, 0, 0], [0, 0, 0.5], [0, 0, 1]], [0.1, 0.0, 0.1], 8), "radii"),
    (lambda: M.loft([[0, 0, 0], [0, 0, 1]], [0.1, 0.1], 8, aspect=0.0), "aspect"),
    (lambda: M.loft([[0, 0, 0], [0, 0, 0]], [0.1, 0.1], 8), "differ"),
    (lambda: M.rounded_box([0.1, 0.1], 0.01), "size"),
    (lambda: M.rounded_box([0.1, 0.1, 0.02], 0.02), "radius"),
    (lambda: M.rounded_box([0.1, 0.1, -0.02], 0.0), "size"),
]


@pytest.mark.parametrize("k", range(len(BAD)))
def test_bad_arguments_are_one_clear_value_error(k):
    make, words = BAD[k]
    with pytest.raises(ValueError, match=words):
        make()


def test_add_mesh_compiles_with_texture_coordinates():
    import mujoco

    spec = mujoco.MjSpec()
    m = M.extrude([[0, 0], [0.1, 0], [0.05, 0.08]], 0.03, bevel=0.004)
    assert M.add_mesh(spec, "prism", m) == "prism"
    body = spec.worldbody.add_body(name="b")
    body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname="prism", density=1000.0)
    model = spec.compile()
    assert model.nmesh == 1 and model.mesh_texcoordnum[0] > 0
    # MuJoCo's mass from the mesh's volume: the mesh is closed and wound outwards
    assert model.body_mass[model.body("b").id] == pytest.approx(1000.0 * M.signed_volume(m), rel=1e-6)


@pytest.mark.parametrize("make", [
    lambda: M.revolve([[0, 0], [1e9, 0], [0, 1]], 8),
    lambda: M.extrude([[0, 0], [1e300, 0], [0, 1]], 0.1),
    lambda: M.loft([[0, 0, 0], [0, 0, 0.1], [0, 0, 0]], [0.01, 0.01, 0.01]),
    lambda: M.loft([[0, 0, 0], [0, 0, 0.1], [0.1, 0, 0.1], [0.1, 0, 0.0]], [0.01, 0.01, 0.01, 0.01]),
    lambda: M.loft([[0, 0, 0], [0, 0, 1]], [1e6, 0.0]),
])
def test_huge_or_degenerate_input_is_refused_without_warnings(make):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow or nan on the way to the error
        with pytest.raises(ValueError):
            make()


@pytest.mark.parametrize("make", [
    lambda: M.revolve(np.column_stack([np.linspace(0.01, 0.02, 4000), np.linspace(0, 1, 4000)]), 512),
    lambda: M.loft(np.column_stack([np.zeros(4000), np.zeros(4000), np.linspace(0, 1, 4000)]), np.full(4000, 0.01), 512),
    lambda: M.rounded_box([0.1, 0.1, 0.1], 0.01, 512),
    lambda: M.extrude([[np.cos(a), np.sin(a)] for a in np.linspace(0, 2 * np.pi, 500, endpoint=False)], 1.0,
                      bevel=0.1, bevel_segments=512),
])
def test_a_mesh_too_large_is_refused_before_it_is_made(make):
    with pytest.raises(ValueError, match="more than"):
        make()
