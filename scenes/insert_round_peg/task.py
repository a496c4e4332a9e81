"""insert_round_peg: "Insert the round block into the round slot".

A shape board with three through-slots (round, square, cross; their order along the board is
randomized) built from box geoms around each opening (MuJoCo has no boolean geometry; the round
slot is an octagon of apothem `round_hole_radius`). The round peg (radius 18-20 mm) fits only the
round slot with ~7-9 mm clearance; a square block of another colour is a decoy object.
Success: the peg's bottom at least `seat_depth_m` below the board top, its axis inside the round
slot's radius, released.
Subgoals: reached, grasped, lifted, aligned (axis over the round slot), inserted (seated), released.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

import mujoco
import numpy as np

import sim2d3d.skills.pick_place as pick_place
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, add_distractors, segment_keepouts
from sim2d3d.tasks.objects import body_xy_yaw, support_z, touches_robot
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import pick_place_subgoals

HERE = Path(__file__).resolve().parent
G = mujoco.mjtGeom
SLOTS = ("round", "square", "cross")


@dataclass(frozen=True)
class InsertRoundPegConfig(TaskConfig):
    """Randomization ranges (uniform, [m] / [rad]) and success thresholds of insert_round_peg."""

    instruction: str = "Insert the {shape} block into the {shape} slot"
    colors: tuple[str, ...] = ("yellow", "blue", "green", "red", "orange", "purple", "pink", "cyan")
    peg_radius: tuple[float, float] = (0.018, 0.02)
    peg_height: tuple[float, float] = (0.065, 0.072)
    peg_mass: float = 0.06
    peg_x: tuple[float, float] = (0.38, 0.47)
    peg_abs_y: tuple[float, float] = (0.18, 0.25)  # side (sign of y) drawn at random
    board_x: tuple[float, float] = (0.52, 0.58)
    board_y: tuple[float, float] = (0.0, 0.06)  # on the side opposite the peg
    board_yaw: tuple[float, float] = (-0.12, 0.12)
    board_height: float = 0.035
    board_half_x: float = 0.055
    slot_pitch: float = 0.095
    round_hole_radius: float = 0.027  # octagon apothem
    square_hole_half: float = 0.016
    cross_half: tuple[float, float] = (0.026, 0.009)  # arm half-length, arm half-width
    seat_depth_m: float = 0.02
    grasp_from_top_m: float = 0.014
    n_distractors: int = 0  # generic distractors include cylinders: a second 'round block'


@dataclass(frozen=True, kw_only=True)
class InsertRoundPegState(TaskState):
    """The peg (xy, radius, height [m]), the board pose, its slots (order along the board, centre xy
    per shape [m]) and the decoy block's xy."""

    peg_xy: np.ndarray
    peg_radius: float
    peg_height: float
    board_xy: np.ndarray
    board_yaw: float
    slot_order: tuple[str, ...]
    slot_xy: Mapping[str, np.ndarray]
    decoy_xy: np.ndarray
    support_z: float = TABLE_TOP_Z  # what the peg stands on [m] (a later round: maybe the board)


def _slot(body, name: str, shape: str, cy: float, c: InsertRoundPegConfig, rgba) -> None:
    """Boxes filling one board cell (centre (0, cy) in the board frame) around its opening."""
    H, bx, cell = c.board_height, c.board_half_x, c.slot_pitch / 2
    a = {"round": c.round_hole_radius, "square": c.square_hole_half, "cross": c.cross_half[0]}[shape]
    kw = dict(type=G.mjGEOM_BOX, rgba=rgba, group=0)
    for s in (-1, 1):  # frame: the +-x bars span the cell, the +-y bars sit between them
        body.add_geom(name=f"{name}_x{s}", size=[(bx - a) / 2, cell, H / 2], pos=[s * (a + bx) / 2, cy, H / 2], **kw)
        body.add_geom(name=f"{name}_y{s}", size=[a, (cell - a) / 2, H / 2], pos=[0, cy + s * (a + cell) / 2, H / 2], **kw)
    if shape == "round":  # corner fillers on the diagonals make the square opening an octagon
        w = 0.5 * a
        for k in range(4):
            ang = np.pi / 4 + k * np.pi / 2
            r = a + w / 2
            body.add_geom(name=f"{name}_d{k}", size=[w / 2, 0.45 * a, H / 2],
                          pos=[r * np.cos(ang), cy + r * np.sin(ang), H / 2],
                          quat=[np.cos(ang / 2), 0, 0, np.sin(ang / 2)], **kw)
    elif shape == "cross":
        b = c.cross_half[1]
        q = (a - b) / 2
        for sx in (-1, 1):
            for sy in (-1, 1):
                body.add_geom(name=f"{name}_c{sx}{sy}", size=[q, q, H / 2],
                              pos=[sx * (b + q), cy + sy * (b + q), H / 2], **kw)
    body.add_geom(type=G.mjGEOM_BOX, size=[a, a, 0.0005], pos=[0, cy, 0.0005],  # the dark slot bottom
                  rgba=[0.08, 0.08, 0.09, 1], group=1, contype=0, conaffinity=0)


class InsertRoundPeg(Task, name="insert_round_peg", skill="pick_place",
                     config=InsertRoundPegConfig, state=InsertRoundPegState):

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        peg_color, decoy_color, board_color = palette.pick(draw.rng, c.colors, k=3)
        side = draw.sign()
        r, h = draw.uniform(c.peg_radius), draw.uniform(c.peg_height)
        peg_xy = np.array([draw.uniform(c.peg_x), side * draw.uniform(c.peg_abs_y)])
        board_xy = np.array([draw.uniform(c.board_x), -side * draw.uniform(c.board_y)])
        board_yaw = draw.uniform(c.board_yaw)
        order = [SLOTS[i] for i in draw.rng.permutation(3)]
        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        peg = spec.worldbody.add_body(name="peg", pos=[*peg_xy, TABLE_TOP_Z + h / 2])
        peg.add_freejoint(name="peg_free")
        peg.add_geom(name="peg", type=G.mjGEOM_CYLINDER, size=[r, h / 2, 0], rgba=palette.rgba(peg_color),
                     mass=c.peg_mass, friction=[1.0, 0.01, 0.001], condim=4, group=0)
        board = spec.worldbody.add_body(name="board", pos=[*board_xy, TABLE_TOP_Z],
                                        quat=[np.cos(board_yaw / 2), 0, 0, np.sin(board_yaw / 2)])
        rgba = [0.55 + 0.4 * v for v in palette.COLORS[board_color]] + [1.0]
        slot_xy = {}
        R = np.array([[np.cos(board_yaw), -np.sin(board_yaw)], [np.sin(board_yaw), np.cos(board_yaw)]])
        for k, shape in enumerate(order):
            cy = (k - 1) * c.slot_pitch
            _slot(board, f"slot_{shape}", shape, cy, c, rgba)
            slot_xy[shape] = board_xy + R @ np.array([0.0, cy])
        keep = [Keepout(*peg_xy, 0.08), Keepout(*board_xy, 0.2)] + segment_keepouts(peg_xy, slot_xy["round"], 0.07)
        for _ in range(200):  # decoy: a square block of another colour
            dxy = np.array([draw.uniform((0.33, 0.5)), draw.uniform((-0.3, 0.3))])
            if all(np.hypot(*(dxy - [o.x, o.y])) > o.radius + 0.03 for o in keep):
                break
        dec = spec.worldbody.add_body(name="decoy_square", pos=[*dxy, TABLE_TOP_Z + 0.03],
                                      quat=[np.cos(0.3), 0, 0, np.sin(0.3)])
        dec.add_freejoint(name="decoy_square_free")
        dec.add_geom(name="decoy_square", type=G.mjGEOM_BOX, size=[0.017, 0.017, 0.03], mass=0.06,
                     rgba=palette.rgba(decoy_color), group=0)
        keep.append(Keepout(*dxy, 0.04))
        distractors = add_distractors(spec, draw.rng, keep, n=c.n_distractors,
                                      exclude_colors=(peg_color, decoy_color))
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)
        return self.episode(
            seed, model, data, robot, instruction=c.instruction.format(shape="round"),
            affordance_geom_ids=(model.geom("peg").id,), attributes={"shape": "round"},
            state=InsertRoundPegState(peg_xy=peg_xy, peg_radius=r, peg_height=h, board_xy=board_xy,
                                      board_yaw=board_yaw, slot_order=tuple(order), slot_xy=MappingProxyType(slot_xy),
                                      decoy_xy=dxy, distractors=distractors),
        )

    def skill_params(self, episode: Episode) -> dict:
        c = self.config  # through-slots: the seated peg stands on the table
        return {"mode": "insert", "place_height_m": 0.003, "grasp_from_top_m": c.grasp_from_top_m,
                "carry_height_m": 0.17, "insert_hover_m": 0.045}

    def replan_state(self, episode: Episode):
        """The peg where it stands now, and on what (it is round: its yaw does not matter)."""
        s = episode.state
        return dataclasses.replace(s, peg_xy=body_xy_yaw(episode, "peg")[0],
                                   support_z=support_z(episode, "peg", s.peg_height / 2))

    def own_objects(self, episode: Episode) -> tuple:
        """The round peg, the board with the slots, the square decoy peg."""
        m = episode.model
        return (scene_object("peg", "peg", "task_object", drawn_geoms(m, "peg")),
                scene_object("board", "board", "reference", drawn_geoms(m, "board")),
                scene_object("decoy_square", "peg", "distractor", drawn_geoms(m, "decoy_square")))

    def expert(self, episode: Episode) -> Expert:
        s = episode.state
        geom = pick_place.GraspGeometry(s.peg_xy, 0.0, s.peg_height, s.support_z)
        p = pick_place.PickPlaceParams.resolve(self.skill_params(episode))
        plan, trace = pick_place.pick_place_plan(geom, np.zeros((0, 2)), s.slot_xy["round"], p,
                                                 retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace)

    subgoals = pick_place_subgoals(
        "peg", rest_z=lambda task, ep: TABLE_TOP_Z + ep.state.peg_height / 2,
        over_goal=lambda task, ep: task._in_slot(ep)[1] <= task.config.round_hole_radius,
        placed=lambda task, ep: task._seated(ep), over_name="aligned", placed_name="inserted")

    def _in_slot(self, episode: Episode) -> tuple[float, float]:
        """How deep the peg's bottom is below the board top [m], and its axis' xy offset from the round slot [m]."""
        s, m, d = episode.state, episode.model, episode.data
        bid = m.body("peg").id
        pos, zax = d.xpos[bid], d.xmat[bid].reshape(3, 3)[:, 2]
        bottom = pos[2] - abs(zax[2]) * s.peg_height / 2
        return TABLE_TOP_Z + self.config.board_height - bottom, float(np.hypot(*(pos[:2] - s.slot_xy["round"])))

    def _seated(self, episode: Episode) -> bool:
        depth, off = self._in_slot(episode)
        return depth >= self.config.seat_depth_m and off <= self.config.round_hole_radius

    def evaluate(self, episode: Episode) -> Outcome:
        c, s, m, d = self.config, episode.state, episode.model, episode.data
        bid = m.body("peg").id
        depth, off = self._in_slot(episode)
        released = not touches_robot(m, d, bid, episode.robot.root_body)
        seated = self._seated(episode)
        start = float(np.hypot(*(s.peg_xy - s.slot_xy["round"])))
        measure = 1.0 if seated else 0.8 * float(np.clip((start - off) / start, 0, 1))
        return Outcome(success=bool(seated and released), measure=measure,
                       details={"seat_depth_m": round(float(depth), 4), "offset_m": round(off, 4), "released": released})


TASK = InsertRoundPeg
