"""tasks.Task declared by class keywords: what they set, the errors they raise, the build template."""

import dataclasses
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from sim2d3d.paths import assets_dir
from sim2d3d.tasks.base import CAMERAS, Draw, Task, TaskConfig, TaskState, rng_for


@dataclasses.dataclass(frozen=True)
class _Config(TaskConfig):
    spot_x: tuple[float, float] = (0.2, 0.4)


@dataclasses.dataclass(frozen=True, kw_only=True)
class _State(TaskState):
    spot_x: float


class _Drawn(Task, name="drawn_spot", skill="push", config=_Config, state=_State):
    """A minimal task whose `make_episode` returns the draws it made, so the template can be checked."""

    def make_episode(self, draw, seed, robot_kind, robot_path):
        return [draw.uniform(self.config.spot_x), draw.choice(("a", "b", "c")), draw.sign(), draw.rng.random()]

    def expert(self, episode):
        raise NotImplementedError

    def evaluate(self, episode):
        raise NotImplementedError


def _declare(**keywords):
    return type("Bad", (Task,), {}, **keywords)


def test_keywords_read_back_as_class_attributes_and_camera_defaults_to_near():
    assert (_Drawn.name, _Drawn.skill, _Drawn.camera) == ("drawn_spot", "push", "near")
    assert _declare(name="seen_from_side", skill="push", config=_Config, state=_State, camera="side").camera == "side"
    assert _Drawn.config_class is _Config and _Drawn.state_class is _State
    assert isinstance(_Drawn().config, _Config) and _Drawn().skill_params(None) == {}


def test_build_hands_make_episode_the_seeds_generator_in_draw_order():
    rng = rng_for("drawn_spot", 7)  # the same calls, made here by hand
    expected = [float(rng.uniform(0.2, 0.4)), ("a", "b", "c")[int(rng.integers(3))],
                1.0 if rng.random() < 0.5 else -1.0, rng.random()]
    assert _Drawn().build(7) == expected
    assert _Drawn().build(8) != expected


def test_draw_makes_one_generator_call_per_draw():
    a, b = np.random.default_rng(3), np.random.default_rng(3)
    d = Draw(a)
    assert d.uniform((-1.0, 2.0)) == b.uniform(-1.0, 2.0)
    assert d.choice([10, 20, 30, 40]) == [10, 20, 30, 40][b.integers(4)]
    assert d.sign() == (1.0 if b.random() < 0.5 else -1.0)
    assert a.random() == b.random()  # both streams advanced alike


def test_unknown_skill_names_the_registered_ones():
    with pytest.raises(ValueError, match=r"'nope'.*not one of.*'wipe'"):
        _declare(name="x", skill="nope", config=_Config, state=_State)


def test_unknown_camera_names_the_scene_cameras():
    with pytest.raises(ValueError, match=r"camera 'top' not one of \('front', 'near', 'side'\)"):
        _declare(name="x", skill="push", camera="top", config=_Config, state=_State)


def test_name_must_be_an_identifier():
    with pytest.raises(ValueError, match="identifier"):
        _declare(name="two words", skill="push", config=_Config, state=_State)


@dataclasses.dataclass(frozen=True)
class _NotATaskConfig:
    horizon_s: float = 1.0


class _UndecoratedState(TaskState):  # inherits TaskState's frozen params but declares no dataclass
    spot_x: float = 0.0


@pytest.mark.parametrize("keywords, message", [
    ({"config": _NotATaskConfig, "state": _State}, "config must be a TaskConfig subclass"),
    ({"config": _Config(), "state": _State}, "config must be a TaskConfig subclass"),
    ({"state": _State}, "config must be a TaskConfig subclass"),
    ({"config": _Config, "state": dict}, "state must be a TaskState subclass"),
    ({"config": _Config, "state": _UndecoratedState}, "must be a @dataclass"),
])
def test_config_and_state_classes_are_checked(keywords, message):
    with pytest.raises(TypeError, match=message):
        _declare(name="x", skill="push", **keywords)


def test_a_non_frozen_state_cannot_be_declared_at_all():
    with pytest.raises(TypeError, match="frozen"):
        @dataclasses.dataclass(kw_only=True)
        class _Mutable(TaskState):
            spot_x: float


def test_a_class_without_a_name_is_a_base_not_a_task():
    class Base(Task):
        def make_episode(self, draw, seed, robot_kind, robot_path): ...
        def expert(self, episode): ...
        def evaluate(self, episode): ...

    with pytest.raises(TypeError, match="is not a task"):
        Base()


def test_the_tabletop_cameras_are_named_views():
    """The tabletop's authored cameras are among the named views (the others are added when asked for)."""
    root = ET.parse(assets_dir() / "tabletop" / "tabletop.xml").getroot()
    assert {c.get("name") for c in root.iter("camera")} <= set(CAMERAS)
