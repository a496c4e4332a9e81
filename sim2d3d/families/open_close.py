"""The open / close family: open or close one part of a library unit of articulated furniture, a drawer
of a drawer unit (named by its place, "the top drawer", when the unit has several) or a cupboard's
door (`families.furniture`). A task of it is data (scenes/<task>/task.yaml): the fields of
`OpenCloseConfig`, its family `open` or `close`.

Roles: the named part (the task object; its bar handle the affordance), the unit (furniture), its
other drawers (decoys). Per seed the task draws a layout holding one of `targets`, the named drawer,
the unit's sizes, pose and finish, and scatters library clutter off the unit, the arm's way and the
part's sweep. `open`: the part starts closed and must end open at least `open_fraction` of the
drawer's travel or `open_deg`. `close`: it starts open by a band drawn per seed (`start_fraction`
of the travel, `start_deg`) and must end within `closed_m` / `closed_deg` of closed. Both: no other
drawer moved more than `others_max_m` from where it started, at any control step (the largest
displacement of each is tracked). The open expert is the pull skill's plan (`skills.pull`), the close
expert the close skill's (grasp the bar, push it home: `skills.close`), both along `Unit.handle_path`
from the part's opening now (a later round plans from where it is: the default `replan_state`).
Subgoals: reached (the handle), handle_grasped, moved_half (half the way to the band), opened / closed.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass

import mujoco
import numpy as np

from sim2d3d.families.furniture import DOOR_UNIT, DRAWER_UNIT, LAYOUTS, PARTS, Unit, build_door, build_drawers
from sim2d3d.paths import assets_dir
from sim2d3d.perturb.distractors import Named, extra_distractors
from sim2d3d.skills.base import get_skill
from sim2d3d.skills.pull import pull_plan
from sim2d3d.tasks.base import Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.library_objects import check_objects, drawn_geom_ids, scatter_clutter
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import Subgoal, robot_touches_geoms, tcp_near_geoms


def _range(cfg, name: str, lo: float, hi: float) -> None:
    a, b = getattr(cfg, name)
    if not lo <= a <= b <= hi:
        raise ValueError(f"{name} must be a range [a, b] with {lo} <= a <= b <= {hi}, got {(a, b)}")


@dataclass(frozen=True)
class OpenCloseConfig(TaskConfig):
    """An open / close task: the part (of `PARTS`), the drawer layouts and the drawers that may be named
    (place words; () every one), the unit's size and pose ranges (uniform, [m] / [rad]), the drawers'
    travel [m] and the door's range [deg], and the bands: opened past, started open within, closed
    within, the other drawers moved at most."""

    instruction: str = "Open the {part} of the {cabinet}"
    part: str = "drawer"  # of PARTS
    layouts: tuple[str, ...] = ("stack2", "stack3")  # of furniture.LAYOUTS (drawers)
    targets: tuple[str, ...] = ()  # the drawers' place words that may be named; () every one
    front_x: tuple[float, float] = (0.44, 0.49)  # the unit's front centre on the table: in view of the near
    front_y: tuple[float, float] = (-0.2, -0.17)  # camera, on the robot's -y side
    front_yaw: tuple[float, float] = (0.2, 0.4)  # front normal from +y towards +x (the camera)
    depth: tuple[float, float] = (0.21, 0.24)
    plinth: tuple[float, float] = (0.035, 0.04)
    stack_width: tuple[float, float] = (0.26, 0.32)
    row_width: tuple[float, float] = (0.38, 0.43)
    stack2_drawer_height: tuple[float, float] = (0.1, 0.12)  # front height per layout
    stack3_drawer_height: tuple[float, float] = (0.08, 0.09)
    row2_drawer_height: tuple[float, float] = (0.11, 0.13)
    door_width: tuple[float, float] = (0.26, 0.32)
    door_height: tuple[float, float] = (0.22, 0.28)
    drawer_handle_length: tuple[float, float] = (0.05, 0.06)
    door_handle_length: tuple[float, float] = (0.07, 0.1)
    handle_radius: tuple[float, float] = (0.006, 0.007)
    handle_standoff: tuple[float, float] = (0.04, 0.046)
    handle_inset: tuple[float, float] = (0.035, 0.05)  # a door's bar axis from its free edge
    travel_m: float = 0.15  # a drawer's slide
    max_angle_deg: float = 109.0  # a door's hinge range
    open_fraction: float = 0.6  # open: the drawer out this much of its travel
    open_deg: float = 50.0  # open: the door past this angle
    pull_fraction: float = 0.8  # the open expert pulls a drawer this far
    pull_deg: float = 75.0  # ... a door this far
    start_fraction: tuple[float, float] = (0.5, 0.8)  # close: the drawer starts open within this band
    start_deg: tuple[float, float] = (30.0, 45.0)  # close: the door starts open within this band (its handle in view)
    closed_m: float = 0.015  # close: the drawer ends within this of closed
    closed_deg: float = 6.0  # close: the door ends within this angle of closed
    push_past_m: float = 0.02  # the close expert pushes a drawer this far past closed (its stop holds it)
    push_past_deg: float = 2.0  # ... a door
    others_max_m: float = 0.03  # the other drawers move at most this far, ever
    arc_step_deg: float = 5.7  # the door's arc, sampled
    distractor_objects: tuple[str, ...] = ("apple", "apple_green", "banana", "lemon", "orange", "carrot", "sponge",
                                           "mug_red", "mug_white", "cup_green", "can_soda")
    horizon_s: float = 20.0

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects")
        if self.part not in PARTS:
            raise ValueError(f"part must be one of {PARTS}, got {self.part!r}")
        bad = [k for k in self.layouts if k not in LAYOUTS]
        if bad or not self.layouts:
            raise ValueError(f"layouts: {bad or 'none'} given; valid: {tuple(LAYOUTS)}")
        places = {w for k in self.layouts for w in LAYOUTS[k]}
        bad = [t for t in self.targets if t not in places]
        if self.part == "door" and self.targets:
            raise ValueError("targets name drawers: a door task has none")
        if bad:
            raise ValueError(f"targets: {bad} are no drawer of layouts {self.layouts} ({', '.join(sorted(places))})")
        for name, top in (("open_fraction", 1.0), ("pull_fraction", 1.0)):
            if not 0 < getattr(self, name) <= top:
                raise ValueError(f"{name} must be in (0, {top}], got {getattr(self, name)}")
        if not 0 < self.open_deg <= self.pull_deg <= self.max_angle_deg:
            raise ValueError("need 0 < open_deg <= pull_deg <= max_angle_deg [deg]")
        _range(self, "start_fraction", self.closed_m / self.travel_m, 1.0)
        _range(self, "start_deg", self.closed_deg, self.max_angle_deg)
        if not 0 < self.closed_m < self.travel_m or not 0 < self.closed_deg < self.max_angle_deg:
            raise ValueError("need 0 < closed_m < travel_m [m] and 0 < closed_deg < max_angle_deg [deg]")
        try:
            self.instruction.format(part="top drawer", cabinet="oak dresser")
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{part}} and {{cabinet}}, got {e}") from None

    def places(self, layout: str) -> tuple[str, ...]:
        """The drawers of `layout` that may be named."""
        return tuple(w for w in LAYOUTS[layout] if not self.targets or w in self.targets)


class LargestMove:
    """Mutable: how far [m or rad] each part has been from where it started, at most, so far."""

    def __init__(self, qpos_adr, start):
        self.qpos_adr, self.start = np.asarray(qpos_adr, int), np.asarray(start, float)
        self.moved = np.zeros(len(self.qpos_adr))

    def update(self, data: mujoco.MjData) -> None:
        np.maximum(self.moved, np.abs(data.qpos[self.qpos_adr] - self.start), out=self.moved)


@dataclass(frozen=True, kw_only=True)
class OpenCloseState(TaskState):
    """The unit built (`furniture.Unit`), the layout drawn ("" a door), the named part's index and
    phrase, the parts' joint qpos addresses and openings at the start, and `largest` (mutable, see
    LargestMove)."""

    unit: Unit
    layout: str
    target: int
    phrase: str
    qpos_adr: np.ndarray
    start_q: np.ndarray
    largest: LargestMove


class OpenCloseTask(Task, config=OpenCloseConfig, state=OpenCloseState):
    """What open and close share: the unit, the named part, its opening, the expert along its handle's
    path; a subclass says where the part starts, where the expert takes it and what counts as done."""

    family = ""

    def start_opening(self, draw: Draw) -> float:
        """The named part's opening at the start [m or rad]."""
        return 0.0

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        spec = mujoco.MjSpec.from_file(str(assets_dir() / "tabletop" / "tabletop.xml"))
        if c.part == "drawer":
            layout = draw.choice([k for k in c.layouts if c.places(k)])
            named = draw.choice(c.places(layout))
            unit = build_drawers(spec, draw, c, layout, c.travel_m)
            target, phrase = unit.places.index(named), f"{named} drawer"
        else:
            layout, unit, target, phrase = "", build_door(spec, draw, c), 0, "door"
        q0 = self.start_opening(draw)
        distractors = scatter_clutter(spec, draw.rng, c.distractor_objects, c.n_distractors, list(unit.keepouts))
        furniture = Named.of(categories=["cabinet", "drawer", "door", "handle"])  # no extra clutter looks like it
        distractors += extra_distractors(spec, list(unit.keepouts), furniture, distractors, [unit.occluder],
                                         camera=self.view_name)
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)
        qadr = np.array([model.joint(j).qposadr[0] for j in unit.joints])
        data.qpos[qadr[target]] = q0
        mujoco.mj_forward(model, data)
        state = OpenCloseState(unit=unit, layout=layout, target=target, phrase=phrase, qpos_adr=qadr,
                               start_q=data.qpos[qadr].copy(), largest=LargestMove(qadr, data.qpos[qadr]),
                               distractors=distractors)
        return self.episode(seed, model, data, robot, instruction=c.instruction.format(part=phrase, cabinet=unit.words),
                            affordance_geom_ids=tuple(model.geom(g).id for g in unit.handle_geoms[target]),
                            attributes={"part": phrase, "cabinet": unit.words}, state=state)

    def opening(self, episode: Episode) -> float:
        """The named part's opening now [m or rad]."""
        s = episode.state
        return float(episode.data.qpos[s.qpos_adr[s.target]])

    def language_frame(self, episode: Episode):
        """What perturb.language paraphrases: the sentence said other ways, the part and the unit named
        by their nouns (the cupboard's by `cabinet_door`'s, a drawer unit's by `cabinet_drawers`')."""
        from sim2d3d.perturb.language_family import part_frame

        unit = DOOR_UNIT if episode.state.unit.part == "door" else DRAWER_UNIT
        return part_frame(self.config.instruction, self.family, episode.state.unit.part, unit)

    def own_objects(self, episode: Episode) -> tuple:
        """The parts (the named one the task object, other drawers decoys), its handle, the unit."""
        m, s = episode.model, episode.state
        if s.unit.part == "door":
            parts = (scene_object("door", "door", "task_object", drawn_geom_ids(m, "cabinet/door")),)
        else:
            parts = tuple(scene_object(f"drawer_{w}", "drawer", "task_object" if k == s.target else "distractor",
                                       drawn_geoms(m, f"drawer_{w}")) for k, w in enumerate(s.unit.places))
        return (*parts, scene_object("handle", "handle", "task_object", episode.affordance_geom_ids),
                scene_object("cabinet", "cabinet", "furniture", drawn_geoms(m, "cabinet", subtree=False)))

    @abc.abstractmethod
    def goal_opening(self, now: float) -> float:
        """Where the expert takes the named part from opening `now` [m or rad]."""

    def expert(self, episode: Episode) -> Expert:
        s, c = episode.state, self.config
        p = get_skill(self.skill).params_class.resolve(self.skill_params(episode))
        now = self.opening(episode)
        path, facing = s.unit.handle_path(s.target, p.grasp_below_top_m, now, self.goal_opening(now),
                                          np.radians(c.arc_step_deg))
        return Expert(plan=pull_plan(path, facing, p, retreat_world=episode.robot.retreat_position), trace_world=path)

    def skill_params(self, episode: Episode) -> dict:
        """A door's: the handle design's typical standoff (the range's middle, not this seed's value)."""
        return {"handle_standoff_m": float(np.mean(self.config.handle_standoff))} if self.config.part == "door" else {}

    def on_control_step(self, episode: Episode) -> None:
        episode.state.largest.update(episode.data)

    @abc.abstractmethod
    def progress(self, episode: Episode) -> float:
        """How far the named part has gone towards its band (1: in it)."""

    def others_moved(self, episode: Episode) -> bool:
        """Another drawer has been moved more than `others_max_m` (ever)."""
        s = episode.state
        return bool(np.any(np.delete(s.largest.moved, s.target) > self.config.others_max_m))

    def evaluate(self, episode: Episode) -> Outcome:
        s, moved = episode.state, self.others_moved(episode)
        progress = self.progress(episode)
        done = progress >= 1.0
        unit = 1.0 if s.unit.part == "drawer" else np.degrees(1.0)
        return Outcome(success=done and not moved, measure=0.0 if moved else float(np.clip(progress, 0.0, 1.0)),
                       details={"opening": round(self.opening(episode) * unit, 4),
                                "unit": "m" if s.unit.part == "drawer" else "deg",
                                "others_moved": moved, "largest_move": (s.largest.moved * unit).round(4).tolist()})


def _subgoals(last: str) -> tuple[Subgoal, ...]:
    return (Subgoal("reached", lambda t, ep: tcp_near_geoms(ep, ep.affordance_geom_ids)),
            Subgoal("handle_grasped", lambda t, ep: robot_touches_geoms(
                ep, [ep.model.geom(g).id for g in ep.state.unit.handle_colliders[ep.state.target]])),
            Subgoal("moved_half", lambda t, ep: t.progress(ep) >= 0.5),
            Subgoal(last, lambda t, ep: t.progress(ep) >= 1.0))


class OpenTask(OpenCloseTask, skill="pull"):
    """Open: from closed, pulled out past the band."""

    family = "open"
    subgoals = _subgoals("opened")

    def band(self) -> float:
        """The opening that counts as open [m or rad]."""
        c = self.config
        return c.open_fraction * c.travel_m if c.part == "drawer" else np.radians(c.open_deg)

    def goal_opening(self, now: float) -> float:
        c = self.config
        if c.part == "drawer":
            return max(c.pull_fraction * c.travel_m, now + 0.2 * c.travel_m)
        return max(np.radians(c.pull_deg), now + np.radians(c.arc_step_deg))

    def progress(self, episode: Episode) -> float:
        return self.opening(episode) / self.band()


class CloseTask(OpenCloseTask, skill="close"):
    """Close: from open (a band drawn per seed), pushed home within the tolerance."""

    family = "close"
    subgoals = _subgoals("closed")

    def start_opening(self, draw: Draw) -> float:
        c = self.config
        return draw.uniform(c.start_fraction) * c.travel_m if c.part == "drawer" else np.radians(
            draw.uniform(c.start_deg))

    def skill_params(self, episode: Episode) -> dict:
        """The open task's, and the grasp at the middle of a typical bar of the handle design (the length
        range's middle, not this seed's): the pads clear of its posts."""
        c = self.config
        length = c.drawer_handle_length if c.part == "drawer" else c.door_handle_length
        return {**super().skill_params(episode), "grasp_below_top_m": float(np.mean(length)) / 2}

    def tolerance(self) -> float:
        """The opening that still counts as closed [m or rad]."""
        return self.config.closed_m if self.config.part == "drawer" else np.radians(self.config.closed_deg)

    def goal_opening(self, now: float) -> float:
        c = self.config
        return -c.push_past_m if c.part == "drawer" else -np.radians(c.push_past_deg)

    def progress(self, episode: Episode) -> float:
        start = float(episode.state.start_q[episode.state.target])
        return (start - self.opening(episode)) / max(start - self.tolerance(), 1e-9)

