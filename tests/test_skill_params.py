"""One rule for every skill's parameters (sim2d3d/skills/base.py): overrides apply, unknown keys and
invalid values raise ValueError naming the field."""

import dataclasses

import pytest

from sim2d3d.skills import SKILLS, get_skill

get_skill("push")  # imports (registers) every skill
NAMES = sorted(SKILLS)


def test_every_skill_is_registered():
    assert NAMES == ["close", "pick_place", "pick_up", "press", "pull", "push", "slide", "turn", "wipe"]


@pytest.mark.parametrize("name", NAMES)
def test_overrides_apply_and_the_defaults_stay(name):
    skill = get_skill(name)
    assert dataclasses.is_dataclass(skill.params_class) and skill.params_class.__dataclass_params__.frozen
    assert skill.resolve_params({}) == skill.resolve_params(None) == skill.params_class()
    field = next(f for f in dataclasses.fields(skill.params_class) if f.name.endswith("speed"))
    p = skill.resolve_params({field.name: 0.123})
    assert getattr(p, field.name) == 0.123
    assert p == dataclasses.replace(skill.params_class(), **{field.name: 0.123})


@pytest.mark.parametrize("name", NAMES)
def test_unknown_and_invalid_params_raise_naming_the_fields(name):
    skill = get_skill(name)
    valid = [f.name for f in dataclasses.fields(skill.params_class)]
    with pytest.raises(ValueError) as err:
        skill.resolve_params({"move_sped": 0.3})
    assert "move_sped" in str(err.value) and all(v in str(err.value) for v in valid)
    for k in skill.params_class.positive:
        with pytest.raises(ValueError, match=k):
            skill.resolve_params({k: 0.0})


@pytest.mark.parametrize("name", NAMES)
def test_a_trace_without_start_and_end_fails_for_every_skill(name):
    from skill_lifts import ROBOT, synthetic_lift

    one_point = synthetic_lift((0.5, 0.0), 0.0, (0.01, 0.01), [[0.5, 0.0, 0.02]])  # a flat box: no object
    sp = get_skill(name).plan(one_point, {}, ROBOT)
    assert sp.failure == "invalid_output" and sp.flags[-1] == "trace_too_short" and len(sp.plan) == 0
    assert sp.flags[:-1] == (("no_object_in_box",) if name == "wipe" else ())  # wipe reports the box too
