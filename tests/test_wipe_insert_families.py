"""The wipe and insert families (sim2d3d.families.wipe, .insert): the holes read back against the generators'
own outline and the library's container, the yaw a peg passes within against a brute-force containment,
the configs' geometry checks, the wrist's turn, the entry tracker and each family's success predicate on
states set by hand (no episode is run: tests/test_families.py runs every declared task once)."""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

import sim2d3d.skills.pick_place as pp
from sim2d3d.execute.plan import top_down_quat
from sim2d3d.families import relations as rel
from sim2d3d.families.insert import InsertConfig, clearance_m, peg_in_r, receptacle_of, yaw_tolerance_deg
from sim2d3d.families.wipe import WipeConfig
from sim2d3d.library import catalog
from sim2d3d.library.sorter_holes import HoleSizes, half_polygon, read_holes
from sim2d3d.tasks.registry import make_task
from sim2d3d.tasks.library_objects import reach_radius
from sim2d3d.tasks.spill import SPILLS


# --- the holes, the clearance and the yaw tolerance ------------------------------------------------------

def test_read_holes_inverts_the_outline_the_generators_write():
    rng = np.random.default_rng(0)
    for _ in range(20):
        sizes = HoleSizes(rng.uniform(0.015, 0.03), rng.uniform(0.01, 0.02), rng.uniform(0.01, 0.02), 48)
        ys = np.sort(rng.uniform(-0.1, 0.1, 3)) + np.array([-0.1, 0.0, 0.1])
        holes = list(zip(("round", "square", "triangle"), ys))
        for side in (-1, 1):
            got = read_holes(half_polygon(side, holes, 0.06, 0.3, sizes))
            assert [h.shape for h in got] == ["round", "square", "triangle"]
            assert np.allclose([h.y for h in got], ys, atol=2e-6)
            assert np.allclose([h.in_r for h in got], [sizes.round_r, sizes.square_half, sizes.triangle_in_r], atol=2e-6)


def test_the_box_round_hole_is_the_library_container_and_the_board_holes_are_a_row():
    box, board = receptacle_of("shape_sorter_box"), receptacle_of("peg_board")
    assert np.allclose(box.holes["round"].centre, catalog.load("shape_sorter_box").container.floor[:2], atol=1e-6)
    assert np.allclose(board.holes["round"].centre, catalog.load("peg_board").container.floor[:2], atol=1e-6)
    assert box.closed and not board.closed and box.top_z == pytest.approx(0.095) and board.top_z == pytest.approx(0.035)
    assert [round(1000 * clearance_m(p, "shape_sorter_box"), 1) for p in ("peg", "peg_square", "peg_triangle")] == [
        8.0, 3.5, 1.5]


def _peg_polygon(peg: str, yaw: float) -> np.ndarray:
    """The peg's cross-section corners, turned by `yaw` (a square of half side in_r, or the library triangle)."""
    if peg == "peg_triangle":
        pts = np.asarray(catalog.load(peg).visual[0].args["polygon_xy"], float)
    else:
        a = peg_in_r(peg)
        pts = np.array([[a, a], [-a, a], [-a, -a], [a, -a]])
    return pts @ rel.rot(yaw).T


def _inside_hole(pts: np.ndarray, shape: str, in_r: float) -> bool:
    """Every point inside the hole polygon (a square of half side in_r; the triangle of inradius in_r, apex +y)."""
    if shape == "square":
        return bool(np.all(np.abs(pts) <= in_r + 1e-12))
    normals = [(0.0, -1.0), (np.sqrt(3) / 2, 0.5), (-np.sqrt(3) / 2, 0.5)]  # outward, the apex towards +y
    return bool(all(np.all(pts @ np.asarray(n) <= in_r + 1e-12) for n in normals))


@pytest.mark.parametrize("peg, receptacle", [("peg_square", "shape_sorter_box"), ("peg_square", "peg_board"),
                                             ("peg_triangle", "shape_sorter_box"), ("peg_triangle", "peg_board")])
def test_the_yaw_tolerance_is_the_largest_turn_the_corners_stay_inside_the_hole(peg, receptacle):
    shape = "square" if peg == "peg_square" else "triangle"
    in_r = receptacle_of(receptacle).holes[shape].in_r
    yaws = np.radians(np.arange(0.0, 20.0, 0.02))
    fits = np.array([_inside_hole(_peg_polygon(peg, y), shape, in_r) for y in yaws])
    brute = float(np.degrees(yaws[np.argmin(fits)])) if not fits.all() else 20.0  # the first turn that does not fit
    assert yaw_tolerance_deg(peg, receptacle) == pytest.approx(brute, abs=0.03)


def test_insert_config_refuses_pegs_the_geometry_does_not_let_through():
    with pytest.raises(ValueError, match="no library grasp"):
        InsertConfig(pegs=("peg_triangle",))
    with pytest.raises(ValueError, match="under min_clearance_m"):
        InsertConfig(pegs=("peg_square",), min_clearance_m=0.004)
    with pytest.raises(ValueError, match="the receptacle turns more"):
        InsertConfig(receptacle_yaw=(-0.35, 0.35))
    with pytest.raises(ValueError, match="same height"):
        InsertConfig(receptacles=("shape_sorter_box", "peg_board"))
    with pytest.raises(ValueError, match="not a library peg"):
        InsertConfig(decoy_pegs=("apple",))


def test_the_wrist_turns_to_the_hole_symmetry_nearest_the_grasp_in_step_with_the_carry():
    rng = np.random.default_rng(3)
    for _ in range(200):
        grasp, target = rng.uniform(-np.pi, np.pi), rng.uniform(-50, 50)
        p = pp.PickPlaceParams(mode="insert", release_yaw_period_deg=90.0, release_yaw_deg=target)
        r = pp.release_yaw_for(grasp, p)
        assert abs(r - grasp) <= np.pi / 4 + 1e-9 and abs(((np.degrees(r) - target) + 45) % 90 - 45) < 1e-6
    assert pp.release_yaw_for(0.3, pp.PickPlaceParams()) is None
    geom = pp.GraspGeometry(np.array([0.4, 0.2]), 0.3, 0.065, 0.0)
    p = pp.PickPlaceParams(mode="insert", grasp_from_top_m=0.02, carry_height_m=0.2)
    vias = np.array([[0.45, 0.1], [0.5, 0.0]])
    plan, _ = pp.pick_place_plan(geom, vias, (0.55, -0.1), p, retreat_world=np.array([0.3, 0.0, 0.4]), release_yaw=-0.2)
    legs = np.linalg.norm(np.diff([[0.4, 0.2], *vias, [0.55, -0.1]], axis=0), axis=1)
    share = np.cumsum(legs) / legs.sum()
    for k, f in enumerate(share):  # the two vias, then above the release: the turn in proportion to the travel
        assert np.allclose(plan[4 + k].quat, top_down_quat(0.3 + (-0.2 - 0.3) * f)) or np.allclose(
            plan[4 + k].quat, -top_down_quat(0.3 + (-0.2 - 0.3) * f))
    same, _ = pp.pick_place_plan(geom, vias, (0.55, -0.1), p, retreat_world=np.array([0.3, 0.0, 0.4]))
    assert all(np.allclose(w.quat, plan[0].quat) for w in same)  # no release_yaw: the grasp's yaw throughout


# --- the insert family's success: through its own hole -----------------------------------------------------

def _place(ep, body: str, xyz, quat=(1.0, 0.0, 0.0, 0.0)) -> None:
    """Puts free body `body` at `xyz` [m] (its origin) and steps the tracker as a control step would."""
    m, d = ep.model, ep.data
    adr = m.jnt_qposadr[m.body_jntadr[m.body(body).id]]
    d.qpos[adr:adr + 7] = [*xyz, *quat]
    mujoco.mj_forward(m, d)


def test_insert_counts_a_peg_only_through_its_own_hole_and_deep_enough():
    task = make_task("insert_square_peg")
    ep = task.build(5003)
    s = ep.state
    assert not task.evaluate(ep).success and s.shape == "square"
    top = s.holes.top_z
    for shape, ok in (("square", True), ("round", False)):  # the square peg also fits the round hole
        xy = s.receptacle_xy + rel.rot(s.receptacle_yaw) @ s.holes.holes[shape].centre
        _place(ep, "peg", (*xy, top + 0.02))
        task.on_control_step(ep)
        assert s.entry.hole == ""
        for z in (top - 0.005, top - 0.03):
            _place(ep, "peg", (*xy, z))
            task.on_control_step(ep)
        assert s.entry.hole == shape and task._inserted(ep)[0] == ok
        _place(ep, "peg", (*xy, top - 0.01))  # through its hole, not yet deep enough
        assert not task._inserted(ep)[0]
    _place(ep, "peg", (*(s.receptacle_xy + [0.3, 0.0]), top + 0.02))
    task.on_control_step(ep)
    _place(ep, "peg", (*(s.receptacle_xy + [0.3, 0.0]), 0.0))  # down beside the box
    task.on_control_step(ep)
    assert s.entry.hole == "none" and not task._inserted(ep)[0]


# --- the wipe family ---------------------------------------------------------------------------------------

@pytest.mark.parametrize("scene", ["wipe_spill_beside_mug", "wipe_juice_with_sponge"])
def test_the_named_spill_is_on_its_side_of_the_reference_and_the_decoy_on_the_other(scene):
    task = make_task(scene)
    bands = rel.Bands()  # pick_place's side bands, as the picture reads
    for seed in (5000,):
        ep = task.build(seed)
        s = ep.state
        r = reach_radius(s.reference)
        sides = [[w for w in ("left_of", "right_of")
                  if rel.side_holds(rel.side_of(st.center_xy, s.reference_xy, r, rel.view_axis(ep.camera, w)), bands)]
                 for st in (s.stain, s.decoy)]
        assert sorted(sum(sides, [])) == ["left_of", "right_of"], (seed, sides)  # one each side
        if task.config.naming == "kind":
            assert s.spill in task.config.spills and s.decoy_spill in SPILLS and s.decoy_spill not in task.config.spills
            assert s.spill in ep.instruction and s.decoy_spill not in ep.instruction
        else:
            assert s.spill == s.decoy_spill and sides[0] == [s.relation] and rel.WORDS[s.relation] in ep.instruction


def test_wipe_needs_the_named_spill_wiped_the_decoy_left_and_nothing_knocked_over():
    task = make_task("wipe_spill_beside_mug")
    ep = task.build(5002)
    s, c = ep.state, task.config

    def wipe(tracker, share):
        n = int(np.ceil(share * tracker.wiped.size))
        tracker.wiped[:] = False
        tracker.wiped[:n] = True
        tracker._n_wiped = n

    assert not task.evaluate(ep).success
    wipe(s.tracker, c.success_fraction)
    assert task.evaluate(ep).success
    wipe(s.decoy_tracker, c.decoy_max_fraction + 0.05)  # the other spill wiped too: not the named one alone
    assert not task.evaluate(ep).success
    wipe(s.decoy_tracker, 0.0)
    m, d = ep.model, ep.data
    adr = m.jnt_qposadr[m.body_jntadr[m.body("reference").id]]
    tilt = np.radians(c.upright_deg + 5)
    d.qpos[adr + 3:adr + 7] = [np.cos(tilt / 2), np.sin(tilt / 2), 0.0, 0.0]  # the mug knocked over
    mujoco.mj_forward(m, d)
    out = task.evaluate(ep)
    assert not out.success and out.details["knocked_over"] == ["reference"]


def test_wipe_config_checks_its_naming():
    with pytest.raises(ValueError, match="naming must be one of"):
        WipeConfig(naming="colour")
    with pytest.raises(ValueError, match="leave one of"):
        WipeConfig(naming="kind", instruction="Wipe up the {spill} with the {tool}", spills=tuple(SPILLS))
    with pytest.raises(ValueError, match="relations must name some of"):
        WipeConfig(relations=("behind",))
    with pytest.raises(ValueError, match="must use"):
        WipeConfig(instruction="Wipe the {spill} spill with the {tool}")
    with pytest.raises(ValueError, match="first collider is a box"):
        WipeConfig(tools=("apple",))
    assert dataclasses.replace(WipeConfig(), tools=("towel:blue",)).tools == ("towel:blue",)
