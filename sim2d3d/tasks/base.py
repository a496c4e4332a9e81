"""Task interface: a seeded scene, its privileged expert, its ground truth and its success test.

A task owns everything that is specific to one tabletop scene; the pipeline (render → prompt →
policy → parse → lift → skill → execute → score) is the same for every task.
"""

from __future__ import annotations

import abc
import dataclasses
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, ClassVar, Mapping, NamedTuple, Sequence

import mujoco
import numpy as np

from sim2d3d.camera.views import CAMERAS, DEFAULT_CAMERA  # noqa: F401  (the named views; a task renders one)
from sim2d3d.execute.plan import Plan
from sim2d3d.tasks.scene_objects import SceneObject, check_scene_objects, common_objects, scene_object
from sim2d3d.tasks.subgoals import Subgoal, advance, as_flags, check_subgoals, subgoal_progress

TABLE_TOP_Z = 0.0
"""Height of the table surface in the world frame [m]; every scene shares it."""


MAX_DISTRACTORS = 50
"""Most clutter objects a scene may ask for: the table has room for fewer (each is tried 200 times),
and `scene.n_distractors=10**12` would try for ever."""


@dataclass(frozen=True)
class TaskConfig:
    """Fields every task config has; a scene's config derives from it (and may change the defaults).

    Every field of a task config is a command-line key: `scene.<field>=value`.
    """

    horizon_s: float = 30.0  # simulated-time budget for one episode [s]
    n_distractors: int = 2  # seeded clutter objects (fewer when there is no room)
    camera_jitter: bool = False  # a small seeded move of the scene camera

    def __post_init__(self):
        if not self.horizon_s > 0:
            raise ValueError(f"horizon_s must be > 0, got {self.horizon_s}")
        if not 0 <= self.n_distractors <= MAX_DISTRACTORS:
            raise ValueError(f"n_distractors must be in 0..{MAX_DISTRACTORS} (the table holds no more), "
                             f"got {self.n_distractors}")


class Placed(NamedTuple):
    """An object put on the table by `build` (a decoy, a distractor): name, shape (a primitive, or the
    library object it is), colour, xy [m]."""

    name: str
    shape: str
    color: str
    xy: tuple[float, float]


@dataclass(frozen=True, kw_only=True)
class TaskState:
    """Privileged, per-episode facts a task's `build` draws (poses, sizes, ids); a frozen dataclass.

    Each task declares its own subclass next to it. Arrays are made read-only, so the facts the
    expert and the success test read cannot drift during an episode. What must change while the
    episode runs (e.g. the wiped stain cells) is an explicit mutable member object, documented as such.
    """

    distractors: tuple[Placed, ...]

    def __post_init__(self):
        for f in dataclasses.fields(self):
            _freeze_arrays(getattr(self, f.name))


def _freeze_arrays(value) -> None:
    """Makes the arrays in `value` (itself, or inside a tuple or a mapping) read-only."""
    if isinstance(value, np.ndarray):
        value.flags.writeable = False
    elif isinstance(value, (tuple, Mapping)):
        for v in value.values() if isinstance(value, Mapping) else value:
            _freeze_arrays(v)


class Expert(NamedTuple):
    """The scripted expert: its plan and the TCP polyline (N, 3) [m] the ground-truth trace is made of."""

    plan: Plan
    trace_world: np.ndarray


class Outcome(NamedTuple):
    """Task result: success, the task's own physical measure in [0, 1] (e.g. the wiped fraction), its
    details and, filled by `Task.outcome`, its ordered subgoals {name: reached} and the progress they
    give (`subgoals.subgoal_progress`; None in what `evaluate` returns)."""

    success: bool
    measure: float
    details: dict
    subgoals: Mapping[str, bool] = MappingProxyType({})
    progress: float | None = None


@dataclass
class Episode:
    """One seeded instance of a task: compiled model, state and privileged facts."""

    task_name: str
    seed: int
    instruction: str
    model: mujoco.MjModel
    data: mujoco.MjData
    robot: Any  # sim2d3d.robot.RobotInfo
    camera: str
    affordance_geom_ids: tuple[int, ...]
    state: TaskState  # privileged, task-specific: the task's `state_class`
    attributes: dict = field(default_factory=dict)  # e.g. {"color": "yellow"}
    subgoals_reached: int = 0  # mutable: how many of the task's ordered subgoals were reached so far
    perturbation: tuple = ()  # sim2d3d.perturb.axis.Perturbation of each axis applied (`perturb.*`; none: ())


class Draw:
    """The seeded random draws of one episode; a scene makes them all, in a fixed order, from here.

    `rng` is the generator itself (for helpers that take one); each method is one call on it, a
    short form of a draw scenes make often.
    """

    __slots__ = ("rng",)

    def __init__(self, rng: np.random.Generator):
        self.rng = rng

    def uniform(self, lo_hi: tuple[float, float]) -> float:
        """One uniform draw in [lo, hi) from a config range."""
        return float(self.rng.uniform(*lo_hi))

    def choice(self, options: Sequence):
        """One of `options`, each equally likely."""
        return options[int(self.rng.integers(len(options)))]

    def sign(self) -> float:
        """+1.0 or -1.0, equally likely (e.g. which side of the table)."""
        return 1.0 if self.rng.random() < 0.5 else -1.0


class Task(abc.ABC):
    """A registered scene. Subclasses live in `scenes/<name>/task.py` next to their MJCF and declare
    themselves with class keywords, checked when the class is made:

        class WipeTable(Task, name="wipe_table", skill="wipe", config=WipeTableConfig, state=WipeTableState):

    `skill` names a registered skill (a multi-step task may pick another one per step in
    `skill_for`, and declares `min_rounds`), `config` is the task's config, a `TaskConfig` subclass
    (instruction template, palette, randomization ranges, thresholds), `state` the frozen `TaskState`
    subclass its episodes carry in `Episode.state`, and `camera` (default `DEFAULT_CAMERA`, "near") one of `CAMERAS`.
    They are read back as the class attributes `name`, `skill`, `camera`, `config_class` and
    `state_class`. A subclass without a `name` is an intermediate base, not a task.
    """

    name: str = ""
    skill: str = ""
    camera: str = DEFAULT_CAMERA
    config_class: type[TaskConfig] | None = None
    state_class: type[TaskState] | None = None
    subgoals: ClassVar[tuple[Subgoal, ...]] = ()
    """The task's stages in order (see `sim2d3d.tasks.subgoals`), latched while the episode runs."""
    min_rounds: ClassVar[int] = 1
    """How many rounds (answer -> motion) the task needs at least: one trace per step (`rounds=`)."""

    body_names: ClassVar[Mapping[str, str]] = {}
    """Role -> the scene's body name, where not the role's own (a later step of a sequence: "item2")."""

    def body(self, role: str) -> str:
        """The scene's body name of `role` ("item", "reference"; `body_names` where a sequence renamed it)."""
        return self.body_names.get(role, role)

    @classmethod
    def round_budget(cls, config: TaskConfig) -> int:
        """How many rounds `rounds=auto` gives an episode of `config`: `min_rounds` (a task with rounds to
        spare, the sequence family's `spare_rounds`, adds them)."""
        return cls.min_rounds
    _models: tuple | None = None  # (ModelCache, key) while `build` runs with one (see `compose`)
    _look: str = "auto"  # while `build` runs: how the robot is drawn (`sim2d3d.robot.ROBOT_LOOKS`)
    _view: str | None = None  # while `build` runs: the camera asked for (None: the task's `camera`)
    _style: tuple = ("flat", 0)  # the render style and the seed while `build` runs (see `compose`)

    def __init_subclass__(cls, *, name: str | None = None, skill: str | None = None,
                          config: type[TaskConfig] | None = None, state: type[TaskState] | None = None,
                          camera: str | None = None, **kwargs):
        super().__init_subclass__(**kwargs)
        declared = {"name": name, "skill": skill, "camera": camera, "config_class": config, "state_class": state}
        for attr, value in declared.items():
            if value is not None:
                setattr(cls, attr, value)
        if cls.name:
            _check_declaration(cls)

    def __init__(self, config: TaskConfig | None = None):
        if not self.name:
            raise TypeError(f"{type(self).__name__} is not a task: declare it with class {type(self).__name__}"
                            "(Task, name=..., skill=..., config=..., state=...)")
        config = config if config is not None else self.config_class()
        if not isinstance(config, self.config_class):
            raise TypeError(f"{type(self).__name__} needs a {self.config_class.__name__}, got {type(config).__name__}")
        self.config = config

    def compose(self, spec: mujoco.MjSpec, rng: np.random.Generator, robot_kind: str, robot_path: str | None):
        """Light jitter, the camera viewed from (jittered when the config asks for it), then the robot.

        Returns (model, data, RobotInfo) at the home pose.
        """
        from sim2d3d.tasks.scene import add_view, compose_with_robot, jitter_camera, jitter_lights

        jitter_lights(spec, rng)
        view = self.view_name
        add_view(spec, view)
        if self.config.camera_jitter:
            jitter_camera(spec, view, rng)
        look = self._look
        style, seed = self._style
        if self._models is not None:  # the same build as before: copies of what it composed
            cache, key = self._models
            return cache.compose(key, lambda: compose_with_robot(spec, robot_kind, robot_path, look, style, seed))
        return compose_with_robot(spec, robot_kind, robot_path, look, style, seed)

    @property
    def view_name(self) -> str:
        """The camera this build renders: the one asked for, else the task's declared `camera`."""
        return self._view or self.camera

    def build(self, seed: int, robot_kind: str = "ours", robot_path: str | None = None, *,
              models=None, robot_look: str = "auto", camera: str | None = None, style: str = "flat",
              variant: str = "") -> Episode:
        """Compile a seeded instance with the robot at home: `make_episode` with this seed's draws.

        models: a `sim2d3d.tasks.compiled.ModelCache`; a build of this task, seed and robot met before
        copies the model it compiled instead of compiling again (the same episode, bitwise).
        robot_look: how the robot is drawn (`sim2d3d.robot.ROBOT_LOOKS`, "auto": our Panda's shells, another
            kind's own meshes; visual geoms only).
        camera: the named view to render (`sim2d3d.camera.CAMERAS`); None or "" is the task's `camera`.
        style: the render style (`render.style`, sim2d3d.library.look.STYLES): what is drawn (varied per
        seed from its own generator), never the physics or a draw of the scene.
        variant: names what else makes this build differ (the build-stage perturbations' draws, which
        sim2d3d.perturb.context hands to the scene code): part of the model cache's key."""
        from sim2d3d.camera.views import camera_view
        from sim2d3d.library.look import STYLES
        from sim2d3d.robot.look import check_look

        if style not in STYLES:
            raise ValueError(f"render style {style!r} not one of {STYLES}")
        self._look, self._view = check_look(robot_look), camera_view(camera).name if camera else None
        self._style = (style, int(seed))
        if models is not None:
            self._models = (models, (self.name, repr(self.config), int(seed), robot_kind, robot_path,
                                     self._look, self.view_name, style, variant))
        try:
            return self.make_episode(Draw(rng_for(self.name, seed)), seed, robot_kind, robot_path)
        finally:
            self._models, self._look, self._view, self._style = None, "auto", None, ("flat", 0)

    def episode(self, seed: int, model: mujoco.MjModel, data: mujoco.MjData, robot, *, instruction: str,
                affordance_geom_ids: tuple[int, ...], state: TaskState, attributes: dict | None = None) -> Episode:
        """An `Episode` of this task (its name and camera filled in) from what `make_episode` made."""
        return Episode(task_name=self.name, seed=seed, instruction=instruction, model=model, data=data, robot=robot,
                       camera=self.view_name, affordance_geom_ids=affordance_geom_ids, state=state,
                       attributes={} if attributes is None else attributes)

    @abc.abstractmethod
    def make_episode(self, draw: Draw, seed: int, robot_kind: str, robot_path: str | None) -> Episode:
        """The scene's seeded instance: every random choice comes from `draw`, in a fixed order."""

    @abc.abstractmethod
    def expert(self, episode: Episode) -> Expert:
        """A TCP plan from privileged state that solves the task, and the path its trace shows."""

    def expert_now(self, episode: Episode, replan: bool = False) -> Expert:
        """The expert from the episode's current state: `expert` on the state `build` drew (the first
        round), or with `replan` on `replan_state` (a later round: objects may have moved)."""
        if not replan:
            return self.expert(episode)
        return self.expert(dataclasses.replace(episode, state=self.replan_state(episode)))

    def replan_state(self, episode: Episode) -> TaskState:
        """`episode.state` with the poses a later round's expert must start from read from `episode.data`.

        Default: the state as drawn (the task's expert reads nothing that moves, or reads it live).
        """
        return episode.state

    def scene_objects(self, episode: Episode) -> tuple[SceneObject, ...]:
        """Every object the scene shows (`tasks.scene_objects`): the task's own (`own_objects`), then
        the table and the distractors; checked (unique names, at least one task object)."""
        return check_scene_objects((*self.own_objects(episode), *common_objects(episode)))

    def own_objects(self, episode: Episode) -> tuple[SceneObject, ...]:
        """The task's own objects (what it acts on, its references, look-alikes, furniture); default:
        the affordance geoms as one task object. Read from the episode as built (static geoms)."""
        return (scene_object("target", "object", "task_object", episode.affordance_geom_ids),)

    def skill_params(self, episode: Episode) -> dict:
        """Parameters the task's skill needs beyond the lifted answer (non-privileged); none by default."""
        return {}

    def skill_for(self, episode: Episode) -> str:
        """The skill of the step the current state asks for (a multi-step task's next step); default
        the declared `skill`. Read when the scene is observed, before the answer."""
        return self.skill

    def affordance_for(self, episode: Episode) -> tuple[int, ...]:
        """The geoms the current step acts on (its ground-truth box); default the episode's
        `affordance_geom_ids`. A multi-step task's expert plans the same step from the same state."""
        return episode.affordance_geom_ids

    def on_control_step(self, episode: Episode) -> None:
        """Called after each control step (e.g. to erase wiped stain)."""

    def control_step(self, episode: Episode) -> None:
        """What the pipeline calls after each control step: `on_control_step`, then the subgoals."""
        self.on_control_step(episode)
        advance(self.subgoals, self, episode)

    def outcome(self, episode: Episode) -> Outcome:
        """`evaluate`, the subgoals reached and the progress they give, when the episode is scored."""
        n = advance(self.subgoals, self, episode)
        out = self.evaluate(episode)
        return out._replace(subgoals=MappingProxyType(as_flags(self.subgoals, n)),
                            progress=subgoal_progress(n, len(self.subgoals), bool(out.success)))

    @abc.abstractmethod
    def evaluate(self, episode: Episode) -> Outcome:
        """Success predicate and the task's physical measure in [0, 1] on the current state."""

    @property
    def horizon_s(self) -> float:
        """Simulated-time budget for one episode [s] (the config's `horizon_s`)."""
        return float(self.config.horizon_s)


def _check_declaration(cls: type[Task]) -> None:
    """Raises TypeError/ValueError, naming the valid choices, unless `cls` declares a usable task."""
    from sim2d3d.skills.base import get_skill

    where = f"task {cls.__name__} ({cls.name!r})"
    if not (isinstance(cls.name, str) and cls.name.isidentifier()):
        raise ValueError(f"{where}: name must be an identifier (its scenes/ folder name), got {cls.name!r}")
    try:
        get_skill(cls.skill)
    except ValueError as e:
        raise ValueError(f"{where}: {e}") from None
    if not (isinstance(cls.min_rounds, int) and cls.min_rounds >= 1):
        raise ValueError(f"{where}: min_rounds must be an int >= 1, got {cls.min_rounds!r}")
    if cls.camera not in CAMERAS:
        raise ValueError(f"{where}: camera {cls.camera!r} not one of {CAMERAS}")
    for key, cls_attr, base in (("config", "config_class", TaskConfig), ("state", "state_class", TaskState)):
        value = getattr(cls, cls_attr)
        if not (isinstance(value, type) and issubclass(value, base)):
            raise TypeError(f"{where}: {key} must be a {base.__name__} subclass, got {value!r}")
    try:
        check_subgoals(cls.subgoals)
    except (TypeError, ValueError) as e:
        raise type(e)(f"{where}: {e}") from None
    if not cls.state_class.__dataclass_params__.frozen or "__dataclass_fields__" not in vars(cls.state_class):
        raise TypeError(f"{where}: state {cls.state_class.__name__} must be a @dataclass(frozen=True, kw_only=True)")


def rng_for(task_name: str, seed: int) -> np.random.Generator:
    """Seeded generator independent of call order and worker count."""
    key = [int(b) for b in task_name.encode()]
    return np.random.default_rng(np.random.SeedSequence([seed, *key]))
