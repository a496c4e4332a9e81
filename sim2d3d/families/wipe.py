"""The wipe family: wipe one of two spills off the table with a named wiping tool (a library object whose
first collider is a box: the dish towel, the sponge). A task of it is data (scenes/<task>/task.yaml): the
fields of `WipeConfig`.

Roles: the `tool` (grasped from the top across its short side and dragged over the spill in table
contact, skill `wipe`: wipe_table's strokes, `skills.wipe.stroke_plan`), the `spill` (the one named), the
`decoy` spill and the `reference` (a library object standing between the two spills). Per seed the
reference stands on the table; the two spills lie on either side of it along the picture's left / right
axis (`relations.view_axis`), each spill's near edge `gap_m` from the reference's disc; the tool lies
nearer the robot than the named spill. The instruction names the spill one of two ways (`naming`):

- `side`: both spills are of one kind and the named one is `left_of` or `right_of` the reference, as the
  picture shows it ("Wipe the coffee spill to the left of the red ceramic mug with the yellow sponge");
- `kind`: the spills are of two kinds and the named one by its kind ("Wipe up the orange juice with the
  blue dish towel"); the reference is then only something on the table.

Success: at least `success_fraction` of the named spill's cells wiped (`tasks.stain.StainTracker`, as
wipe_table), at most `decoy_max_fraction` of the decoy's, and nothing knocked over (the reference and
the clutter upright within `upright_deg`). Subgoals, as wipe_table's: reached, grasped (the tool),
on_stain (a first cell of the named spill wiped), wiped_half, wiped (success).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np

from sim2d3d.families import relations as rel
from sim2d3d.library import catalog
from sim2d3d.paths import assets_dir
from sim2d3d.perturb.distractors import Named, extra_distractors
from sim2d3d.skills.wipe import StrokeParams, WipeGeometry, stroke_path, stroke_plan
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, segment_keepouts
from sim2d3d.tasks.library_objects import (add_object, bowl_choice, check_choices, check_objects, colour_of,
                                           describe, drawn_geom_ids, foot_box, reach_radius, scatter_by_height)
from sim2d3d.tasks.objects import body_xy_yaw
from sim2d3d.tasks.scene_objects import drawn_geoms, prefixed_geoms, scene_object
from sim2d3d.tasks.spill import SPILLS, SpillLook, SpillShape, add_spill
from sim2d3d.tasks.stain import CELL_PREFIX, StainTracker
from sim2d3d.tasks.subgoals import Subgoal, fingers_hold, tcp_near_body

NAMINGS = ("side", "kind")
"""How the instruction names the spill: by its side of the reference, or by what spilled."""
SIDES = ("left_of", "right_of")
"""The sides a named spill lies on (across the strokes: the hand, thin that way, passes the reference)."""
SPILL_WORDS = tuple(sorted({w for kind in SPILLS for w in kind.split()}))
"""The words of what may spill ("coffee", "juice", ...): no other thing is called by a noun with one."""
DECOY_PREFIX = "decoy_" + CELL_PREFIX
"""The decoy spill's cells (not named `CELL_PREFIX`...: the named spill's tracker counts only its own)."""


@dataclass(frozen=True)
class WipeConfig(TaskConfig):
    """A wipe task: its choices (library names; "name:colour" tints a tool or re-glazes a reference in a
    palette colour), the instruction template ({spill}, {relation}, {reference}, {tool}), ranges
    (uniform, [m] / [rad]) and bands."""

    instruction: str = "Wipe the {spill} spill {relation} the {reference} with the {tool}"
    naming: str = "side"  # of NAMINGS
    relations: tuple[str, ...] = SIDES  # naming side: the named spill's side, one drawn per seed
    tools: tuple[str, ...] = ("sponge",)
    spills: tuple[str, ...] = ("coffee", "tea")  # what the named spill is (side: the decoy's too)
    references: tuple[str, ...] = ("mug_red", "mug_white")
    distractor_objects: tuple[str, ...] = ("block_natural", "block_blue", "block_arch", "cup_green", "box_tea")  # no
    # fruit: a round or lying one rolls at a touch (or on its own), and "knocked over" reads the tilt
    reference_x: tuple[float, float] = (0.53, 0.57)
    reference_y: tuple[float, float] = (-0.03, 0.03)
    gap_m: tuple[float, float] = (0.05, 0.07)  # a spill's near edge from the reference's disc
    stain_semi_x: tuple[float, float] = (0.04, 0.06)
    stain_semi_y: tuple[float, float] = (0.045, 0.06)
    tool_back_m: tuple[float, float] = (0.07, 0.1)  # the tool's centre this much nearer the robot than the
    # named spill's near end
    tool_dy_m: tuple[float, float] = (-0.03, 0.03)  # ... and this much beside its centre
    tool_yaw: tuple[float, float] = (-0.25, 0.25)  # about the yaw that lays its long side along y
    tool_mass_kg: float = 0.08
    clutter_clear_above_m: float = 0.06  # clutter taller than this keeps half its extra height more clear
    success_fraction: float = 0.8
    decoy_max_fraction: float = 0.3
    upright_deg: float = 30.0
    press_depth_m: float = 0.004  # a model's answer: the wipe skill's TCP this far below the grasp height in the drag
    passes: int = 2  # the expert wipes the strokes this many times, back and forth (the weak grip keeps the
    # tool on the table only part of the time: a model's answer, dragged at a fixed press, more so)
    carry_lift_m: float = 0.01  # the expert: the tool this high while carried to the first stroke

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects")
        check_choices(self.tools, "tools")
        check_choices(self.references, "references")
        for entry in self.tools:
            d = catalog.load(bowl_choice(entry)[0])
            if d.base != "free" or not d.collision or d.collision[0].type != "box":
                raise ValueError(f"tools: {entry!r} is not a free library object whose first collider is a box")
        if self.naming not in NAMINGS:
            raise ValueError(f"naming must be one of {NAMINGS}, got {self.naming!r}")
        bad = [k for k in self.spills if k not in SPILLS]
        if bad or not self.spills:
            raise ValueError(f"spills must name some of {', '.join(SPILLS)}, got {self.spills}")
        if self.naming == "kind" and set(self.spills) == set(SPILLS):
            raise ValueError(f"naming kind: the decoy is a kind not in spills, leave one of {', '.join(SPILLS)} out")
        if self.naming == "side" and (not self.relations or set(self.relations) - set(SIDES)):
            raise ValueError(f"relations must name some of {SIDES}, got {self.relations}")
        for name in ("reference_x", "reference_y", "gap_m", "stain_semi_x", "stain_semi_y", "tool_back_m",
                     "tool_dy_m", "tool_yaw"):
            lo, hi = getattr(self, name)
            if not lo <= hi:
                raise ValueError(f"{name} must be (lo, hi) with lo <= hi, got {getattr(self, name)}")
        if not (0 < self.decoy_max_fraction < self.success_fraction <= 1):
            raise ValueError("fractions: 0 < decoy_max_fraction < success_fraction <= 1")
        if not 1 <= self.passes <= 4:
            raise ValueError(f"passes must be in 1..4, got {self.passes}")
        if not (self.tool_mass_kg > 0 and 0 < self.upright_deg < 90 and self.gap_m[0] > 0):
            raise ValueError("tool_mass_kg > 0, upright_deg in (0, 90) and gap_m > 0 [m]")
        needs = ("{relation}", "{reference}", "{spill}") if self.naming == "side" else ("{spill}",)
        if not all(k in self.instruction for k in (*needs, "{tool}")):
            raise ValueError(f"instruction must use {', '.join((*needs, '{tool}'))} (naming {self.naming})")
        try:
            self.instruction.format(spill="", relation="", reference="", tool="")
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{spill}}, {{relation}}, {{reference}}, {{tool}}, got {e}") from None


def tool_frame(half_xy, yaw: float) -> tuple[np.ndarray, float]:
    """The tool's footprint size (x, y) [m] and yaw [rad] with its long side along y (`stroke_path`'s
    frame; the same rectangle), from its half extents and body yaw."""
    hx, hy = (float(v) for v in half_xy)
    return (np.array([2 * hx, 2 * hy]), yaw) if hy >= hx else (np.array([2 * hy, 2 * hx]), yaw - np.pi / 2)


def upright_tilt_deg(data: mujoco.MjData, body: int) -> float:
    """The angle [deg] of body `body`'s z axis from the world's (it stood upright at the start)."""
    return float(np.degrees(np.arccos(np.clip(data.xmat[body].reshape(3, 3)[2, 2], -1.0, 1.0))))


@dataclass(frozen=True, kw_only=True)
class WipeState(TaskState):
    """The drawn roles: the tool (library object, colour, its wiper box's full size x, y, height [m] in
    `tool_frame`'s frame, its body xy [m] and that frame's yaw [rad]), the named spill (its shape, kind,
    relation: "" under naming kind) and its tracker, the decoy spill (shape, kind) and its tracker
    (both mutable: they mark the cells wiped so far, every control step), the reference (library
    object, colour, xy [m])."""

    tool: str
    tool_colour: str
    tool_size: np.ndarray
    tool_xy: np.ndarray
    tool_yaw: float
    stain: SpillShape
    spill: str
    relation: str
    tracker: StainTracker
    decoy: SpillShape
    decoy_spill: str
    decoy_tracker: StainTracker
    reference: str
    reference_colour: str
    reference_xy: np.ndarray


class WipeTask(Task, skill="wipe", config=WipeConfig, state=WipeState):
    """The family's task; a declared task is a named subclass with its own config defaults."""

    family = "wipe"

    def language_frame(self, episode: Episode):
        """What perturb.language paraphrases: the sentence, what spilled, its side and the tool kept."""
        from sim2d3d.perturb.language_family import wipe_frame, wipe_sentence

        s = episode.state
        return wipe_frame(wipe_sentence(self.config.instruction, s.relation), s.spill, s.relation, SPILL_WORDS)

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        tool, tool_colour = bowl_choice(draw.choice(c.tools))
        ref, ref_colour = bowl_choice(draw.choice(c.references))
        side = draw.choice(c.relations if c.naming == "side" else SIDES)
        spill = draw.choice(c.spills)
        decoy_spill = spill if c.naming == "side" else draw.choice([k for k in SPILLS if k not in c.spills])
        ref_xy = np.array([draw.uniform(c.reference_x), draw.uniform(c.reference_y)])
        axis = rel.view_axis(self.view_name, side)
        stains = []
        for sign in (1.0, -1.0):  # the named spill on `side`, the decoy opposite
            semi = (draw.uniform(c.stain_semi_x), draw.uniform(c.stain_semi_y))
            along = float(np.abs(axis) @ semi)  # the rectangle's half extent along the axis
            centre = ref_xy + sign * axis * (reach_radius(ref) + draw.uniform(c.gap_m) + along)
            stains.append(SpillShape(center_xy=tuple(float(v) for v in centre), semi_axes=semi,
                                     seed=int(draw.rng.integers(2**31))))
        stain, decoy = stains
        box = foot_box(tool)
        yaw = draw.uniform(c.tool_yaw) + (0.0 if box.half[1] >= box.half[0] else np.pi / 2)
        tool_xy = np.array([stain.center_xy[0] - stain.semi_axes[0] - draw.uniform(c.tool_back_m),
                            stain.center_xy[1] + draw.uniform(c.tool_dy_m)])

        spec = mujoco.MjSpec.from_file(str(assets_dir() / "tabletop" / "tabletop.xml"))
        add_object(spec, "reference", ref, ref_xy, draw.uniform((-np.pi, np.pi)), ref_colour)
        tool_def = catalog.load(tool)._replace(mass=c.tool_mass_kg)
        catalog.build(spec, tool_def, name="tool", pos=(*tool_xy, TABLE_TOP_Z), yaw=yaw,
                      rgba=palette.rgba(tool_colour) if tool_colour else None)
        add_spill(spec, stain, SpillLook(spill, stain.seed), TABLE_TOP_Z)
        add_spill(spec, decoy, SpillLook(decoy_spill, decoy.seed), TABLE_TOP_Z, prefix=DECOY_PREFIX)
        keep = [Keepout(*tool_xy, 0.1), Keepout(*ref_xy, reach_radius(ref) + 0.02)]
        keep += [Keepout(*s.center_xy, float(np.hypot(*s.semi_axes)) + 0.06) for s in stains]
        keep += segment_keepouts(tool_xy, stain.center_xy, 0.09)
        distractors = scatter_by_height(spec, draw.rng, c.distractor_objects, c.n_distractors, keep,
                                        c.clutter_clear_above_m)
        named = Named.of([tool], tool_colour or colour_of(tool), categories=["stain"], references=[ref],
                         named_colours=[ref_colour or colour_of(ref)])
        distractors += extra_distractors(spec, keep, named, distractors, camera=self.view_name)
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)

        wiper, table = model.geom("tool/collision0").id, model.geom("table_top").id
        size, frame_yaw = tool_frame(model.geom_size[wiper, :2], yaw)
        said = {"spill": spill, "relation": rel.WORDS[side] if c.naming == "side" else "",
                "reference": describe(ref, ref_colour), "tool": describe(tool, tool_colour)}
        state = WipeState(tool=tool, tool_colour=tool_colour, tool_size=np.array([*size, 2 * model.geom_size[wiper, 2]]),
                          tool_xy=tool_xy, tool_yaw=float(frame_yaw), stain=stain, spill=spill,
                          relation=side if c.naming == "side" else "", tracker=StainTracker(model, wiper, table),
                          decoy=decoy, decoy_spill=decoy_spill,
                          decoy_tracker=StainTracker(model, wiper, table, prefix=DECOY_PREFIX), reference=ref,
                          reference_colour=ref_colour, reference_xy=ref_xy, distractors=distractors)
        return self.episode(seed, model, data, robot, instruction=c.instruction.format(**said),
                            affordance_geom_ids=drawn_geom_ids(model, "tool"),
                            attributes={k: v for k, v in said.items() if v}, state=state)

    def skill_params(self, episode: Episode) -> dict:
        """The wipe skill's press (a task constant: the skill sees no state)."""
        return {"press_depth": self.config.press_depth_m}

    def replan_state(self, episode: Episode) -> WipeState:
        """The tool where it lies now (a later round grasps it there and wipes the whole spill again)."""
        xy, yaw = body_xy_yaw(episode, "tool")
        box = foot_box(episode.state.tool)
        return dataclasses.replace(episode.state, tool_xy=xy, tool_yaw=tool_frame(box.half, yaw)[1])

    def own_objects(self, episode: Episode) -> tuple:
        """The tool, the named spill, the reference; the decoy spill."""
        m, s = episode.model, episode.state
        return (scene_object("tool", catalog.load(s.tool).category, "task_object", drawn_geoms(m, "tool")),
                scene_object("spill", "stain", "reference", prefixed_geoms(m, CELL_PREFIX)),
                scene_object("reference", catalog.load(s.reference).category, "reference",
                             drawn_geoms(m, "reference")),
                scene_object("decoy_spill", "stain", "distractor", prefixed_geoms(m, DECOY_PREFIX)))

    def expert(self, episode: Episode) -> Expert:
        """wipe_table's: boustrophedon strokes over the named spill (`stroke_path`), wiped stroke by stroke
        with the tool held on the table; the trace is the strokes' ends at grasp height."""
        s = episode.state
        geom = WipeGeometry(grasp_xy=s.tool_xy, yaw=s.tool_yaw, object_height=float(s.tool_size[2]),
                            support_z=TABLE_TOP_Z)
        once = stroke_path(s.stain, s.tool_size, s.tool_yaw, s.tool_xy).reshape(-1, 2, 2)
        back = once[::-1, ::-1]  # the same strokes in reverse, each from its end
        strokes = np.concatenate([once if k % 2 == 0 else back for k in range(self.config.passes)])
        plan, trace_world = stroke_plan(geom, strokes, s=StrokeParams(carry_lift_m=self.config.carry_lift_m),
                                        retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace_world)

    subgoals = (
        Subgoal("reached", lambda task, ep: tcp_near_body(ep, "tool")),
        Subgoal("grasped", lambda task, ep: fingers_hold(ep, "tool")),
        Subgoal("on_stain", lambda task, ep: ep.state.tracker.fraction > 0.0),
        Subgoal("wiped_half", lambda task, ep: ep.state.tracker.fraction >= task.config.success_fraction / 2),
        Subgoal("wiped", lambda task, ep: task._wiped(ep)[0]),
    )

    def on_control_step(self, episode: Episode) -> None:
        episode.state.tracker.update(episode.data)
        episode.state.decoy_tracker.update(episode.data)

    def _standing(self, episode: Episode) -> dict[str, float]:
        """Each free object but the tool (the reference, the clutter) and its tilt now [deg]."""
        m, d = episode.model, episode.data
        names = ["reference", *(p.name for p in episode.state.distractors)]
        return {n: upright_tilt_deg(d, m.body(n).id) for n in names
                if m.body(n).jntnum > 0}  # a fixed reference (a mat) cannot fall

    def _wiped(self, episode: Episode) -> tuple[bool, dict]:
        """Success: the named spill wiped, the decoy mostly not, nothing knocked over; with the details."""
        c, s = self.config, episode.state
        tilts = self._standing(episode)
        knocked = sorted(n for n, t in tilts.items() if t > c.upright_deg)
        ok = s.tracker.fraction >= c.success_fraction and s.decoy_tracker.fraction <= c.decoy_max_fraction
        return bool(ok and not knocked), {
            "wiped_fraction": s.tracker.fraction, "decoy_wiped_fraction": s.decoy_tracker.fraction,
            "stain_cells": int(s.tracker.wiped.size), "knocked_over": knocked}

    def evaluate(self, episode: Episode) -> Outcome:
        success, details = self._wiped(episode)
        return Outcome(success=success, measure=episode.state.tracker.fraction, details=details)

