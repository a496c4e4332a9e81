"""The press family: press one named button of a library button panel (a fixed articulated object whose
buttons are sprung slide parts, e.g. `button_panel`: red, green and blue caps in a row), named by its
colour ("Press the red button") or by its place in the picture ("Press the left button"). A task of it
is data (scenes/<task>/task.yaml): the fields of `PressConfig`.

Roles: the named `button` (a part of the panel) and the `panel`, its other buttons decoys. Per seed the
task draws the named button of `targets` and the panel's pose (its front, the legend plates' side,
facing the cameras; its row across the table), and scatters library clutter off the panel and the arm's
way to it. A button's colour word is the palette colour nearest its cap's; its place is its rank
along the camera's image-right axis (left, middle, right). Success: the named button's slide travelled
at least `threshold_m` down and no other button's did, at any control step (the deepest travel of
each is tracked). The expert is `press_plan` onto the named cap's top; the oracle follows from it as for
every scene (the panel is fixed: a later round's expert reads the cap where it is, the default
`replan_state`). Subgoals: reached (the named cap), touched, pressed (past `threshold_m`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from sim2d3d.families.relations import view_axis
from sim2d3d.families.step import Made, Roles, own_episode
from sim2d3d.library import catalog
from sim2d3d.perturb.distractors import Named, extra_distractors
from sim2d3d.skills.press import PressParams, press_plan
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.button_panel import library_pieces
from sim2d3d.tasks.distractors import Keepout, segment_keepouts
from sim2d3d.tasks.library_objects import check_objects, footprint_radius, scatter_clutter
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import Subgoal, body_geoms, robot_touches_geoms, tcp_near_body

NAMINGS = ("colour", "place")
"""How an instruction names the button: by its cap's colour, or by its place in the picture."""
PLACES = {2: ("left", "right"), 3: ("left", "middle", "right")}
"""The place words of a row of 2 or 3 buttons, left to right in the picture."""


def colour_word(rgba) -> str:
    """The palette colour nearest (in rgb) to a cap's `rgba`."""
    rgb = np.asarray(rgba[:3], float)
    return min(palette.COLORS, key=lambda k: float(np.linalg.norm(np.subtract(palette.COLORS[k], rgb))))


def buttons_of(panel: str) -> tuple[tuple[str, str], ...]:
    """(part name, colour word) of each button of library panel `panel`, in its row order; ValueError
    for an object that is no button panel."""
    library_pieces(panel)  # checks the panel: housing, bezel, legend plate, sliding button
    return tuple((p.name, colour_word(p.visual[0].material.rgba)) for p in catalog.load(panel).parts
                 if p.joint.type == "slide")


@dataclass(frozen=True)
class PressConfig(TaskConfig):
    """A press task: the library panel, how the button is named, which buttons may be named (part
    names; () every one), the panel's pose ranges (uniform, [m] / [rad]), the caps' spring preload and
    the pressed band [m]."""

    instruction: str = "Press the {button}"
    panel: str = "button_panel"
    naming: str = "colour"  # of NAMINGS
    targets: tuple[str, ...] = ()  # the panel's parts that may be named, one drawn per seed
    panel_x: tuple[float, float] = (0.45, 0.58)
    panel_y: tuple[float, float] = (-0.12, 0.12)
    panel_yaw: tuple[float, float] = (-0.35, 0.35)  # 0: the row runs along world y, the front faces +x
    preload_m: float = 0.004  # spring reference above the rest: a cap rests at its stop
    threshold_m: float = 0.006  # travel that counts as pressed
    expert_press_m: float = 0.012  # fingertip depth below the cap top the expert commands
    distractor_objects: tuple[str, ...] = ("apple", "apple_green", "banana", "lemon", "orange", "carrot", "sponge",
                                           "mug_red", "mug_white", "cup_green", "can_soda")
    path_clearance_m: float = 0.06  # clutter keeps this far from the line robot base -> panel
    horizon_s: float = 20.0

    def __post_init__(self):
        super().__post_init__()
        check_objects(self, "distractor_objects")
        if self.panel not in catalog.names():
            raise ValueError(f"panel: {self.panel!r} is not a library object")
        buttons = buttons_of(self.panel)
        names = [n for n, _ in buttons]
        if self.naming not in NAMINGS:
            raise ValueError(f"naming must be one of {NAMINGS}, got {self.naming!r}")
        bad = [t for t in self.targets if t not in names]
        if bad:
            raise ValueError(f"targets: {bad} are not buttons of {self.panel!r} ({', '.join(names)})")
        colours = [c for _, c in buttons]
        if self.naming == "colour" and len(set(colours)) < len(colours):
            raise ValueError(f"naming 'colour': the buttons of {self.panel!r} share colours {colours}")
        if self.naming == "place" and len(buttons) not in PLACES:
            raise ValueError(f"naming 'place' needs a row of {' or '.join(map(str, PLACES))} buttons, "
                             f"{self.panel!r} has {len(buttons)}")
        travel = -min(p.joint.range[0] for p in catalog.load(self.panel).parts)
        if not 0 < self.threshold_m < travel:
            raise ValueError(f"threshold_m must be in (0, {travel}) (the buttons' travel) [m], got {self.threshold_m}")
        if not 0 < self.expert_press_m <= PressParams().max_press_m:
            raise ValueError(f"expert_press_m must be in (0, {PressParams().max_press_m}] [m]")
        try:
            self.instruction.format(button="red button")
        except (KeyError, IndexError) as e:
            raise ValueError(f"instruction may use only {{button}}, got {e}") from None

    @property
    def choices(self) -> tuple[str, ...]:
        """The buttons that may be named (every one when `targets` is empty)."""
        return self.targets or tuple(n for n, _ in buttons_of(self.panel))


class DeepestTravel:
    """Mutable: the deepest travel [m] each button has reached so far, updated every control step."""

    def __init__(self, qpos_adr):
        self.qpos_adr = np.asarray(qpos_adr, int)
        self.travel_m = np.zeros(len(self.qpos_adr))

    def update(self, data: mujoco.MjData) -> None:
        np.maximum(self.travel_m, -data.qpos[self.qpos_adr], out=self.travel_m)


@dataclass(frozen=True, kw_only=True)
class PressState(TaskState):
    """The panel's pose (xy [m], yaw [rad]), its buttons (part names, colour words, place words, body
    ids, slide-joint qpos addresses) in row order, the named one's index, its phrase, and `deepest`
    (mutable, see DeepestTravel)."""

    panel_xy: np.ndarray
    panel_yaw: float
    parts: tuple[str, ...]
    colours: tuple[str, ...]
    places: tuple[str, ...]
    body_ids: tuple[int, ...]
    qpos_adr: np.ndarray
    target: int
    phrase: str
    deepest: DeepestTravel


def places_in_view(xy: np.ndarray, camera: str) -> tuple[str, ...]:
    """The place word of each button at `xy` (rows of world x, y [m]) in the named camera's picture."""
    order = np.argsort(np.asarray(xy, float) @ view_axis(camera, "right_of"))
    words = PLACES.get(len(order), ())
    out = [""] * len(order)
    for rank, k in enumerate(order):
        out[k] = words[rank] if words else ""
    return tuple(out)


class PressTask(Task, skill="press", config=PressConfig, state=PressState):
    """The family's task; a declared task is a named subclass with its own config defaults."""

    family = "press"

    def language_frame(self, episode: Episode):
        """What perturb.language paraphrases: "Press the {button}" said other ways."""
        from sim2d3d.perturb.language_family import press_frame

        return press_frame(self.config.instruction)

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        def scatter(spec, roles):  # its clutter objects, then the perturbation's extras, clear of one keepout list
            keep = list(roles.keepouts)
            distractors = scatter_clutter(spec, draw.rng, roles.clutter_objects, self.config.n_distractors, keep)
            return distractors + extra_distractors(spec, keep, roles.named, distractors, camera=self.view_name)

        return own_episode(self, draw, seed, robot_kind, robot_path, scatter)

    role_bodies = ("panel",)
    """The bodies its roles add (`families.step`)."""

    def roles(self, draw: Draw, spec: mujoco.MjSpec) -> Roles:
        """The named button and the panel's pose drawn, the panel added to `spec` (`families.step`); the
        draft: (the panel built, its xy, yaw, the named button's part name)."""
        c = self.config
        named = draw.choice(c.choices)
        xy = np.array([draw.uniform(c.panel_x), draw.uniform(c.panel_y)])
        yaw = draw.uniform(c.panel_yaw)
        # the library panel's row runs along its local x, its front faces local -y: turned a quarter
        # more, the row runs across the table and the front faces the cameras (+x)
        panel = catalog.build(spec, c.panel, name="panel", pos=(*xy, TABLE_TOP_Z), yaw=yaw + np.pi / 2)
        for part in panel.parts:
            spec.joint(part.joint).springref = c.preload_m
        keep = (Keepout(*xy, footprint_radius(c.panel) + 0.05), *segment_keepouts((0.0, 0.0), xy, c.path_clearance_m))
        said = dict(buttons_of(c.panel))[named] if c.naming == "colour" else ""
        extra = Named.of(colour=said, by_colour=False, named_colours=[said] if said else [],
                         categories=["button", catalog.load(c.panel).category])
        panel_disc = (Keepout(*xy, footprint_radius(c.panel)),)
        return Roles(panel_disc, panel_disc, keep, extra, (), tuple(c.distractor_objects), (panel, xy, yaw, named))

    def made(self, roles: Roles, model, data, distractors: tuple) -> Made:
        """The buttons' ids and places in the picture, the phrase naming the button, its cap as the
        affordance (`families.step`)."""
        c = self.config
        panel, xy, yaw, named = roles.draft
        colours = dict(buttons_of(c.panel))
        parts = tuple(p.name for p in panel.parts)
        target = parts.index(named)
        mujoco.mj_kinematics(model, data)
        bodies = tuple(model.body(p.body).id for p in panel.parts)
        places = places_in_view(data.xpos[list(bodies), :2], self.view_name)
        phrase = f"{colours[named] if c.naming == 'colour' else places[target]} button"
        qadr = np.array([model.joint(p.joint).qposadr[0] for p in panel.parts])
        state = PressState(panel_xy=xy, panel_yaw=yaw, parts=parts, colours=tuple(colours[p] for p in parts),
                           places=places, body_ids=bodies, qpos_adr=qadr, target=target, phrase=phrase,
                           deepest=DeepestTravel(qadr), distractors=distractors)
        return Made(state, c.instruction.format(button=phrase),
                    tuple(model.geom(g).id for g in panel.parts[target].visual_geoms),
                    {"button": phrase, "color": colours[named], "place": places[target]})

    def own_objects(self, episode: Episode) -> tuple:
        """The named button, the other buttons, the panel holding them."""
        m, s = episode.model, episode.state
        buttons = tuple(scene_object(p, "button", "task_object" if k == s.target else "distractor",
                                     drawn_geoms(m, m.body(b).name))
                        for k, (p, b) in enumerate(zip(s.parts, s.body_ids)))
        return (*buttons, scene_object("panel", catalog.load(self.config.panel).category, "furniture",
                                       drawn_geoms(m, "panel", subtree=False)))

    def expert(self, episode: Episode) -> Expert:
        s, c = episode.state, self.config
        p = PressParams.resolve(self.skill_params(episode))
        mujoco.mj_kinematics(episode.model, episode.data)
        base = episode.data.xpos[s.body_ids[s.target]]  # the cap's rest frame: panel top, on the button axis
        top_z = float(base[2]) + library_pieces(c.panel).cap_top_m  # the dome's apex
        plan, trace = press_plan(base[:2].copy(), top_z, top_z - c.expert_press_m + p.fingertip_below_tcp_m, p,
                                 retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace)

    def on_control_step(self, episode: Episode) -> None:
        episode.state.deepest.update(episode.data)

    def _target_body(self, episode: Episode) -> int:
        return episode.state.body_ids[episode.state.target]

    subgoals = (
        Subgoal("reached", lambda t, ep: tcp_near_body(ep, t._target_body(ep))),
        Subgoal("touched", lambda t, ep: robot_touches_geoms(ep, body_geoms(ep, t._target_body(ep)))),
        Subgoal("pressed", lambda t, ep: ep.state.deepest.travel_m[ep.state.target] >= t.config.threshold_m),
    )

    def evaluate(self, episode: Episode) -> Outcome:
        s, thr = episode.state, self.config.threshold_m
        travel = s.deepest.travel_m
        decoy_pressed = bool(np.any(np.delete(travel, s.target) >= thr))
        hit = bool(travel[s.target] >= thr)
        measure = 0.0 if decoy_pressed else float(np.clip(travel[s.target] / thr, 0.0, 1.0))
        return Outcome(success=hit and not decoy_pressed, measure=measure,
                       details={"max_travel_m": travel.round(4).tolist(), "target": s.parts[s.target],
                                "threshold_m": thr, "decoy_pressed": decoy_pressed})
