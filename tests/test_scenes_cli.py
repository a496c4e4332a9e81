import cv2
import numpy as np
import pytest

from sim2d3d.scenes import main
from scene_sample import SCENES
from sim2d3d.tasks.registry import scene_names

SAMPLE = f"scenes=[{','.join(SCENES)}]"  # the sheets render the per-scene tests' sample


def test_lists_every_scene_with_skill_and_instruction(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == len(scene_names())
    assert any(line.startswith("wipe_table") and "skill=wipe" in line and "towel" in line for line in out)
    assert any(line.startswith("drawer_then_place") and "rounds=2 " in line and "drawer" in line for line in out)


def test_scenes_picks_the_scenes_listed_in_the_order_given(capsys):
    assert main(["scenes=[wipe_table,put_mug_left_of_bowl]"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [ln.split()[0] for ln in out] == ["wipe_table", "put_mug_left_of_bowl"]
    assert main(["scenes=[wipe_table,nope]"]) == 2
    assert "unknown scene(s) nope" in capsys.readouterr().err


def test_contact_sheet_has_a_tile_per_scene_and_seed(tmp_path):
    path = tmp_path / "sheet.png"
    assert main([f"sheet={path}", "seeds=2", SAMPLE]) == 0
    img = cv2.imread(str(path))
    assert img.shape == (240 * len(SCENES), 2 * 320, 3)
    assert img.std() > 10  # not a blank image


@pytest.mark.parametrize("argv, says", [(["shet=x"], "did you mean sheet="), (["sheet=x.png", "seeds=abc"], "seeds"),
                                        (["sheet=x.png", "seeds=0"], "seeds"), (["foo"], "key=value"),
                                        (["sheet="], "sheet"), (["scene.n_distractors=-1"], "scene.n_distractors")])
def test_bad_arguments_are_rejected_in_one_line(capsys, tmp_path, argv, says):
    """`seeds=abc` listed the scenes, then a traceback; a word that is not key=value printed the whole doc."""
    assert main(argv) == 2
    got = capsys.readouterr()
    err = got.err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and says in err[0], got.err
    assert got.out == "" and not (tmp_path / "x.png").exists()


@pytest.mark.parametrize("arg, message", [
    ("seeds=0", "seeds: expected an integer in [1, 32]"), ("seeds=x", "seeds: expected an integer"),
    ("seeds=-1", "seeds: expected"), ("seeds=\u00b2", "seeds: expected"), ("seeds=33", "seeds: expected"),
    ("style=photo", "style: expected one of flat, studio"), ("shadows=maybe", "shadows: expected true or false"),
    ])
def test_bad_sheet_options_are_one_line(tmp_path, capsys, arg, message):
    arg = arg.encode().decode("unicode_escape")
    assert main([f"sheet={tmp_path / 's.png'}", arg] if not arg.startswith("sheet=") else [arg]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not (tmp_path / "s.png").exists()


def test_studio_contact_sheet_renders_every_scene(tmp_path):
    """`style=studio shadows=true`: one tile per scene, dressed (more colour variety than flat's grey)."""
    path = tmp_path / "studio.png"
    assert main([f"sheet={path}", "seeds=1", "style=studio", "shadows=true", SAMPLE]) == 0
    img = cv2.imread(str(path))
    assert img.shape == (240 * len(SCENES), 320, 3)
    flat_path = tmp_path / "flat.png"
    assert main([f"sheet={flat_path}", "seeds=1", "style=flat", "shadows=false", SAMPLE]) == 0
    flat = cv2.imread(str(flat_path))
    assert not np.array_equal(img, flat)
    for row in range(len(SCENES)):  # each tile re-dressed: walls, floor, table differ from flat's
        tile, tile_flat = img[240 * row + 34: 240 * (row + 1)], flat[240 * row + 34: 240 * (row + 1)]
        assert (np.abs(tile.astype(int) - tile_flat).max(axis=2) > 25).mean() > 0.3


def test_the_sheet_defaults_are_the_runs():
    """A contact sheet shows what a run renders by default: its style, shadows and each scene's camera."""
    from sim2d3d.config import load_config
    from sim2d3d.scenes import parse

    args, _ = parse([])
    cfg = load_config([])
    assert (args["style"], args["shadows"], args["camera"]) == (cfg.render.style, cfg.render.shadows, None)
    assert (cfg.render.style, cfg.render.shadows) == ("studio", True)


def test_scene_fields_apply_to_every_listed_scene(capsys):
    from sim2d3d.tasks.registry import task_class

    assert main([]) == 0
    plain = capsys.readouterr().out.splitlines()
    for line, name in zip(plain, scene_names()):
        assert f"distractors={task_class(name).config_class().n_distractors} " in line
    assert main(["scene.n_distractors=0", "scene.horizon_s=9"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == len(scene_names()) and all("distractors=0 " in ln and "horizon=9s" in ln for ln in out)
    assert main(["scene.towel_mass=1"]) == 2  # a field of wipe_table only
    assert "scene.towel_mass" in capsys.readouterr().err


def test_a_sheet_from_a_named_camera_with_the_shelled_panda(tmp_path, capsys):
    paths = [tmp_path / "front.png", tmp_path / "near.png"]
    assert main([f"sheet={paths[0]}", "seeds=1", "camera=front", SAMPLE]) == 0
    assert main([f"sheet={paths[1]}", "seeds=1", "camera=near", "robot.look=shells", SAMPLE]) == 0
    a, b = (cv2.imread(str(p)) for p in paths)
    assert a.shape == b.shape and not (a == b).all()
    for bad, what in (("camera=top", "not one of front, near, side"), ("robot.look=shiny", "not one of auto, plain, shells")):
        assert main([bad]) == 2
        err = capsys.readouterr().err
        assert what in err and len(err.strip().splitlines()) == 1
