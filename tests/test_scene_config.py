"""Scene config on the command line: `scene=NAME` picks the scene, `scene.<field>=value` sets a field."""

import dataclasses
import json

import pytest

from sim2d3d.config import ConfigError, load_config, task_config, to_dict
from sim2d3d.run import main
from sim2d3d.sweep.config import make_plan
from sim2d3d.tasks.registry import scene_names, task_class


def _fields(scene):
    return [f.name for f in dataclasses.fields(task_class(scene).config_class)]


def test_scene_name_and_out_interpolation_are_unchanged():
    cfg = load_config(["scene=open_door", "seed=4"])
    assert cfg.scene == "open_door" and cfg.out == "outputs/open_door/seed4"
    assert load_config(["scene=open_door", "out=o/${scene}/s${seed}"]).out == "o/open_door/s0"
    assert task_config(cfg) == task_class("open_door").config_class()


def test_overrides_are_typed_by_the_chosen_scene():
    cfg = load_config(["scene.horizon_s=12", "scene=press_button", "scene.n_buttons=[3,3]",
                       "scene.colors=[red,blue,green]"])
    c = task_config(cfg)
    assert type(c) is task_class("press_button").config_class
    assert c.horizon_s == 12.0 and isinstance(c.horizon_s, float)
    assert c.n_buttons == (3, 3) and c.colors == ("red", "blue", "green")
    assert c.threshold_m == type(c)().threshold_m  # untouched fields keep the scene's default


@pytest.mark.parametrize("scene", ["wipe_table", "open_drawer"])
def test_an_unknown_field_is_one_line_naming_the_valid_ones(scene):
    with pytest.raises(ConfigError) as e:
        load_config([f"scene={scene}", "scene.n_distracters=0"])
    msg = str(e.value)
    assert "\n" not in msg and "scene.n_distracters" in msg and scene in msg
    assert all(f"scene.{f}" in msg for f in _fields(scene))
    other = next(f for s in scene_names() for f in _fields(s) if f not in _fields(scene))
    assert f"scene.{other}," not in msg + ","  # only the chosen scene's fields


@pytest.mark.parametrize("item", ["scene.n_distractors=two", "scene.camera_jitter=maybe",
                                  "scene.towel_x=[0.1,0.2,0.3]"])
def test_a_bad_value_names_its_key(item):
    with pytest.raises(ConfigError) as e:
        load_config([item])
    assert item.split("=")[0] in str(e.value) and "\n" not in str(e.value)


def test_the_configs_own_checks_run_on_load():
    with pytest.raises(ConfigError, match="n_distractors"):
        load_config(["scene.n_distractors=-1"])
    with pytest.raises(ConfigError, match="success_angle_rad"):
        load_config(["scene=open_door", "scene.success_angle_rad=2.5"])


def test_camera_jitter_is_a_scene_field_not_a_run_key():
    with pytest.raises(ConfigError) as e:
        load_config(["camera_jitter=true"])
    assert "scene.camera_jitter" in str(e.value)
    assert task_config(load_config(["scene.camera_jitter=true"])).camera_jitter is True


def test_run_cli_errors_with_rc_2(capsys):
    assert main(["scene.nope=1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: scene.nope") and len(err.splitlines()) == 1


@pytest.mark.parametrize("scene", ["press_button", "place_next_to"])
def test_help_lists_the_chosen_scenes_fields_as_overrides_that_parse_back(scene, capsys):
    assert main([f"scene={scene}", "--help"]) == 0
    lines = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("scene.")]
    assert [ln.split("=", 1)[0] for ln in lines] == [f"scene.{f}" for f in _fields(scene)]
    defaults = task_class(scene).config_class()
    for ln in lines:  # each line is a valid override giving the default back
        item = ln.split("  # ")[0].rstrip()
        assert task_config(load_config([f"scene={scene}", item])) == defaults, item


def test_result_json_records_every_resolved_scene_field(tmp_path):
    assert main(["scene=press_button", "scene.n_distractors=0", f"out={tmp_path}", "quiet=true"]) == 0
    rec = json.loads((tmp_path / "result.json").read_text())
    expected = dataclasses.asdict(task_class("press_button").config_class(n_distractors=0))
    assert rec["config"]["task"] == json.loads(json.dumps(expected)) and rec["config"]["scene"] == "press_button"
    assert rec["scene"] == "press_button"


def test_sweeps_over_a_scene_field_and_check_it_for_every_scene(tmp_path):
    plan = make_plan(["scenes=[wipe_table,open_door]", "seeds=0:2", "scene.n_distractors=[0,1]", f"out={tmp_path}"])
    assert plan.swept_keys == ("scene.n_distractors",)
    assert "open_door/seed=1/scene.n_distractors=0" in {s.key for s in plan.specs}
    spec = next(s for s in plan.specs if s.key == "open_door/seed=1/scene.n_distractors=1")
    assert task_config(load_config(list(spec.overrides))).n_distractors == 1
    fixed = make_plan(["scenes=[wipe_table,open_door]", "seeds=0", "scene.horizon_s=9"])
    assert fixed.base_config["task"] == {"horizon_s": 9.0}
    assert fixed.base_hash != make_plan(["scenes=[wipe_table,open_door]", "seeds=0"]).base_hash
    with pytest.raises(ConfigError, match="open_door"):  # a wipe_table field is not one of open_door's
        make_plan(["scenes=[wipe_table,open_door]", "seeds=0", "scene.towel_mass=[0.05,0.1]"])


def test_a_task_takes_only_its_own_config_class():
    from sim2d3d.tasks.registry import make_task

    with pytest.raises(TypeError, match="WipeTableConfig"):
        make_task("wipe_table", task_class("open_door").config_class())
    assert make_task("wipe_table", n_distractors=0).config.n_distractors == 0
