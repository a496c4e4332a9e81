"""press_button: "Press the {color} button".

A fixed panel on the table carries a row of 2-4 spring-loaded push buttons of different colours
(slide joints along z with a preloaded spring and damping, so they return up and stay calm under
random contact). The Panda presses the named one from above with its closed fingers. Success: the
named button travelled past `threshold_m` and no decoy did at any time (maxima tracked each
control step). Subgoals: reached (the named cap), touched, pressed (past `threshold_m`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from sim2d3d.skills.press import PressParams, press_plan
from sim2d3d.tasks import palette
from sim2d3d.tasks.base import TABLE_TOP_Z, Draw, Episode, Expert, Outcome, Task, TaskConfig, TaskState
from sim2d3d.tasks.distractors import Keepout, add_distractors
from sim2d3d.tasks.scene_objects import drawn_geoms, scene_object
from sim2d3d.tasks.subgoals import Subgoal, body_geoms, robot_touches_geoms, tcp_near_body

HERE = Path(__file__).resolve().parent


@dataclass(frozen=True)
class PressButtonConfig(TaskConfig):
    """Randomization ranges (uniform, [m] / [rad]), button mechanics and success threshold."""

    instruction: str = "Press the {color} button"
    colors: tuple[str, ...] = ("yellow", "blue", "green", "red", "orange", "purple", "pink", "cyan")
    n_buttons: tuple[int, int] = (2, 4)  # inclusive
    panel_x: tuple[float, float] = (0.45, 0.58)
    panel_y: tuple[float, float] = (-0.12, 0.12)
    panel_yaw: tuple[float, float] = (-0.35, 0.35)  # the row runs along the panel's local y
    panel_height: tuple[float, float] = (0.03, 0.045)
    panel_depth: float = 0.08  # along the panel's local x
    panel_shade: tuple[float, float] = (0.25, 0.8)  # grey level of the panel
    spacing: tuple[float, float] = (0.05, 0.056)  # button centre to centre
    button_radius: tuple[float, float] = (0.012, 0.015)
    protrusion_m: float = 0.016  # cap top above the panel top when released
    travel_m: float = 0.018  # joint range (cap top flush with the panel at 0.016)
    stiffness: float = 300.0  # [N/m]
    preload_m: float = 0.004  # spring reference above the rest position: the cap rests at its stop
    damping: float = 3.0  # [N s/m]
    threshold_m: float = 0.006  # travel that counts as pressed
    expert_press_m: float = 0.012  # fingertip depth below the cap top the expert commands
    horizon_s: float = 20.0


class MaxTravel:
    """Mutable: the deepest travel [m] each button has reached so far, updated every control step."""

    def __init__(self, qpos_adr: np.ndarray):
        self.qpos_adr = qpos_adr
        self.travel_m = np.zeros(len(qpos_adr))

    def update(self, data: mujoco.MjData) -> None:
        np.maximum(self.travel_m, -data.qpos[self.qpos_adr], out=self.travel_m)


@dataclass(frozen=True, kw_only=True)
class PressButtonState(TaskState):
    """The buttons' colours (in row order) and the named one's index, the panel pose and height [m],
    per button its body id and slide-joint qpos address, and `max_travel` (mutable, see MaxTravel)."""

    colors: tuple[str, ...]
    target: int
    panel_xy: np.ndarray
    panel_yaw: float
    panel_height: float
    button_body_ids: tuple[int, ...]
    button_qadr: np.ndarray
    max_travel: MaxTravel


class PressButton(Task, name="press_button", skill="press", config=PressButtonConfig, state=PressButtonState):

    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        c = self.config
        n = int(draw.rng.integers(c.n_buttons[0], c.n_buttons[1] + 1))
        colors = palette.pick(draw.rng, c.colors, k=n)
        target = int(draw.rng.integers(n))
        xy = np.array([draw.uniform(c.panel_x), draw.uniform(c.panel_y)])
        yaw = draw.uniform(c.panel_yaw)
        h = draw.uniform(c.panel_height)
        spacing, radius = draw.uniform(c.spacing), draw.uniform(c.button_radius)
        half_len = n * spacing / 2 + 0.01
        shade = draw.uniform(c.panel_shade)

        spec = mujoco.MjSpec.from_file(str(HERE / "scene.xml"))
        panel = spec.worldbody.add_body(name="panel", pos=[*xy, TABLE_TOP_Z],
                                        quat=[np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)])
        panel.add_geom(name="panel", type=mujoco.mjtGeom.mjGEOM_BOX, size=[c.panel_depth / 2, half_len, h / 2],
                       pos=[0, 0, h / 2], rgba=[shade, shade, shade * 1.03, 1], group=0)
        cap_half = 0.01
        for k, col in enumerate(colors):
            y_k = (k - (n - 1) / 2) * spacing
            panel.add_geom(name=f"bezel{k}", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[radius + 0.005, 0.001, 0],
                           pos=[0, y_k, h + 0.001], rgba=[0.12, 0.12, 0.13, 1], group=1, contype=0, conaffinity=0)
            b = panel.add_body(name=f"button{k}", pos=[0, y_k, h])
            b.add_joint(name=f"button{k}_slide", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1],
                        range=[-c.travel_m, 0.0], limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                        stiffness=c.stiffness, springref=c.preload_m, damping=c.damping, armature=0.001)
            b.add_geom(name=f"button{k}", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[radius, cap_half, 0],
                       pos=[0, 0, c.protrusion_m - cap_half], rgba=palette.rgba(col), mass=0.015, group=0)
            spec.add_exclude(bodyname1="panel", bodyname2=f"button{k}")  # the cap slides into its hole
        keep = [Keepout(*xy, half_len + 0.07)]
        distractors = add_distractors(spec, draw.rng, keep, n=c.n_distractors, exclude_colors=colors)
        model, data, robot = self.compose(spec, draw.rng, robot_kind, robot_path)

        qadr = np.array([model.joint(f"button{k}_slide").qposadr[0] for k in range(n)])
        return self.episode(
            seed, model, data, robot, instruction=c.instruction.format(color=colors[target]),
            affordance_geom_ids=(model.geom(f"button{target}").id,),
            attributes={"color": colors[target]},
            state=PressButtonState(colors=tuple(colors), target=target, panel_xy=xy, panel_yaw=yaw, panel_height=h,
                                   button_body_ids=tuple(model.body(f"button{k}").id for k in range(n)),
                                   button_qadr=qadr, max_travel=MaxTravel(qadr), distractors=distractors),
        )

    def own_objects(self, episode: Episode) -> tuple:
        """The named button, the other buttons, the panel holding them."""
        m, s = episode.model, episode.state
        buttons = tuple(scene_object(f"button{k}", "button", "task_object" if k == s.target else "distractor",
                                     drawn_geoms(m, f"button{k}")) for k in range(len(s.colors)))
        return (*buttons, scene_object("panel", "button panel", "furniture", drawn_geoms(m, "panel", subtree=False)))

    def expert(self, episode: Episode) -> Expert:
        s, c = episode.state, self.config
        p = PressParams.resolve(self.skill_params(episode))
        body = s.button_body_ids[s.target]
        mujoco.mj_kinematics(episode.model, episode.data)
        base = episode.data.xpos[body]  # the cap's rest frame: panel top, on the button axis
        top_z = float(base[2]) + c.protrusion_m
        plan, trace = press_plan(base[:2].copy(), top_z, top_z - c.expert_press_m + p.fingertip_below_tcp_m, p,
                                 retreat_world=episode.robot.retreat_position)
        return Expert(plan=plan, trace_world=trace)

    subgoals = (
        Subgoal("reached", lambda task, ep: tcp_near_body(ep, task._target_body(ep))),
        Subgoal("touched", lambda task, ep: robot_touches_geoms(ep, body_geoms(ep, task._target_body(ep)))),
        Subgoal("pressed", lambda task, ep: ep.state.max_travel.travel_m[ep.state.target] >= task.config.threshold_m),
    )

    def _target_body(self, episode: Episode) -> int:
        return episode.state.button_body_ids[episode.state.target]

    def on_control_step(self, episode: Episode) -> None:
        episode.state.max_travel.update(episode.data)

    def evaluate(self, episode: Episode) -> Outcome:
        s, thr = episode.state, self.config.threshold_m
        travel = s.max_travel.travel_m
        t = s.target
        decoy_pressed = bool(np.any(np.delete(travel, t) >= thr))
        hit = bool(travel[t] >= thr)
        measure = 0.0 if decoy_pressed else float(np.clip(travel[t] / thr, 0.0, 1.0))
        return Outcome(
            success=hit and not decoy_pressed,
            measure=measure,
            details={"max_travel_m": travel.round(4).tolist(), "target": t, "colors": list(s.colors),
                     "decoy_pressed": decoy_pressed},
        )


TASK = PressButton
