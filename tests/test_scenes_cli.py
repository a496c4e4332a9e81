import cv2
import pytest

from sim2d3d.scenes import main
from sim2d3d.tasks.registry import scene_names


def test_lists_every_scene_with_skill_and_instruction(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == len(scene_names())
    assert any(line.startswith("wipe_table") and "skill=wipe" in line and "towel" in line for line in out)
    assert any(line.startswith("drawer_then_place") and "rounds=2 " in line and "drawer" in line for line in out)


def test_contact_sheet_has_a_tile_per_scene_and_seed(tmp_path):
    path = tmp_path / "sheet.png"
    assert main([f"sheet={path}", "seeds=2"]) == 0
    img = cv2.imread(str(path))
    assert img.shape == (240 * len(scene_names()), 2 * 320, 3)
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
