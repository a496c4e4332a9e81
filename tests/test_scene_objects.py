"""The record's `objects`: every scene declares its objects (tasks.scene_objects), each box in view is
the segmentation's own (checked by brute force with OpenCV), and the field reads back (since schema 4)."""

import cv2
import numpy as np
import pytest

from sim2d3d.config.sections import RenderConfig
from sim2d3d.render import SceneRenderer
from sim2d3d.results import SCHEMA, EpisodeResult
from sim2d3d.results.fields import FieldError
from sim2d3d.tasks.registry import make_task
from scene_sample import SCENES
from sim2d3d.tasks.scene_objects import (CATEGORIES, ROLES, SceneObject, check_scene_objects, drawn_geoms,
                                         scene_object)
from sim2d3d.tasks.visible import objects_in_view

W, H = 320, 240
SEEDS = (3, 11)


def _render(scene: str, seed: int, camera: str | None = None, style: str = RenderConfig.style):
    task = make_task(scene)
    ep = task.build(seed, camera=camera, style=style)
    r = SceneRenderer(ep.model, width=W, height=H)
    try:
        seg = r.render_all(ep.data, ep.camera, rgb=False).seg
    finally:
        r.close()
    return task, ep, seg


def _brute_force(seg: np.ndarray, geom_ids) -> tuple[list[int] | None, int]:
    """The box [x0, y0, x1, y1) and pixel count of `geom_ids` in `seg`, by OpenCV over the mask."""
    mask = np.zeros(seg.shape, np.uint8)
    for g in geom_ids:
        mask[seg == g] = 1
    if not mask.any():
        return None, 0
    x, y, w, h = cv2.boundingRect(mask)
    return [x, y, x + w, y + h], int(mask.sum())


CASES = [(s, seed, None, "flat") for s in SCENES for seed in SEEDS] + \
        [(s, 5, "near", "flat") for s in ("open_drawer", "place_next_to", "press_button")] + \
        [(s, 6, None, "studio") for s in ("open_door", "wipe_table")]


@pytest.mark.parametrize("scene,seed,camera,style", CASES,
                         ids=[f"{s}-{k}-{c or 'default'}-{st}" for s, k, c, st in CASES])
def test_every_box_in_view_is_the_segmentations_own(scene, seed, camera, style):
    task, ep, seg = _render(scene, seed, camera, style)
    declared = task.scene_objects(ep)
    seen = {o.name: o for o in objects_in_view(seg, declared, (W, H))}
    assert [o.name for o in declared if o.name in seen] == list(seen)  # the declared order
    for o in declared:
        box, pixels = _brute_force(seg, o.geom_ids)
        if box is None:
            assert o.name not in seen, f"{o.name}: out of view, yet listed"
            continue
        v = seen[o.name]
        assert v.box_px.tolist() == box and v.pixels == pixels, o.name
        np.testing.assert_allclose(v.box, np.array(box, float) * 1000 / [W, H, W, H], atol=1e-9)
        assert (v.category, v.role) == (o.category, o.role)


@pytest.mark.parametrize("scene", SCENES)
def test_every_scene_declares_a_visible_task_object_and_plain_nouns(scene):
    for seed in SEEDS:
        task, ep, seg = _render(scene, seed)
        declared = task.scene_objects(ep)
        assert all(o.category in CATEGORIES and o.category != "object" and o.role in ROLES for o in declared)
        assert len({o.name for o in declared}) == len(declared)
        seen = objects_in_view(seg, declared, (W, H))
        assert any(o.role == "task_object" for o in seen), f"{scene} seed {seed}: no task object in view"
        assert {"table"} <= {o.name for o in seen}
        robot = set(drawn_geoms(ep.model, ep.robot.root_body))
        assert not any(robot & set(o.geom_ids) for o in declared), "a scene object holds robot geoms"


def test_the_studio_tables_legs_and_apron_are_the_tables():
    """render.style=studio draws the table's legs and apron outside its body: they are the table's too."""
    task, ep, seg = _render("put_in_bowl", 3, style="studio")
    m = ep.model
    table = next(o for o in task.scene_objects(ep) if o.name == "table")
    studio = [g for g in range(m.ngeom) if m.body(int(m.geom_bodyid[g])).name == "studio"
              and not (m.geom(g).name or "").startswith("studio_wall")]
    assert studio and set(studio) <= set(table.geom_ids)
    assert np.isin(seg, studio).any()  # and they are in view
    flat = next(o for o in make_task("put_in_bowl").scene_objects(make_task("put_in_bowl").build(3))
                if o.name == "table")
    assert len(flat.geom_ids) < len(table.geom_ids)


def test_the_affordance_is_inside_a_task_object():
    """The ground truth's geoms belong to a declared task object (the handle, the block, the button)."""
    for scene in SCENES:
        task, ep, _ = _render(scene, SEEDS[0])
        tasks = [set(o.geom_ids) for o in task.scene_objects(ep) if o.role == "task_object"]
        assert any(set(ep.affordance_geom_ids) <= t for t in tasks), scene


def test_objects_in_view_on_a_made_up_image():
    seg = np.full((6, 8), -1, np.int32)
    seg[1:3, 2:5] = 7  # geom 7: rows 1-2, cols 2-4
    seg[4, 7] = 9
    objs = (SceneObject("a", "block", "task_object", (7,)), SceneObject("both", "cabinet", "furniture", (7, 9)),
            SceneObject("gone", "ball", "distractor", (3, 500)), SceneObject("c", "mark", "reference", (9,)))
    out = objects_in_view(seg, objs, (8, 6))
    assert [o.name for o in out] == ["a", "both", "c"]
    assert out[0].box_px.tolist() == [2, 1, 5, 3] and out[0].pixels == 6
    assert out[1].box_px.tolist() == [2, 1, 8, 5] and out[1].pixels == 7
    assert out[2].box_px.tolist() == [7, 4, 8, 5] and out[2].pixels == 1
    np.testing.assert_allclose(out[1].box, [250, 1000 / 6, 1000, 5000 / 6])
    assert objects_in_view(seg, (), (8, 6)) == ()


@pytest.mark.parametrize("args,match", [
    (("x", "thing", "task_object", (1,)), "category 'thing' not one of"),
    (("x", "block", "hero", (1,)), "role 'hero' not one of"),
    (("x", "block", "task_object", ()), "needs geom ids"),
    (("x", "block", "task_object", (-1,)), "needs geom ids"),
    (("", "block", "task_object", (1,)), "non-empty string"),
])
def test_a_bad_scene_object_is_one_clear_error(args, match):
    with pytest.raises(ValueError, match=match):
        scene_object(*args)


def test_a_scene_needs_unique_names_and_a_task_object():
    a = scene_object("a", "block", "task_object", (1,))
    with pytest.raises(ValueError, match="share names"):
        check_scene_objects((a, a))
    with pytest.raises(ValueError, match="no task object"):
        check_scene_objects((scene_object("b", "bowl", "reference", (2,)),))


OBJ = {"name": "block", "category": "block", "role": "task_object", "box": [1.5, 2, 30, 40.25],
       "box_px": [1, 1, 10, 10], "pixels": 81}


def test_objects_round_trip_and_old_records_read_with_none():
    rec = EpisodeResult("s", 1, objects=(OBJ,))
    assert rec.schema == SCHEMA == 6 and rec.objects[0].pixels == 81
    back = EpisodeResult.from_json(rec.to_json())
    assert back == rec and back.to_dict()["objects"] == [OBJ]
    old = {k: v for k, v in rec.to_dict().items() if k != "objects"} | {"schema": 3}
    assert EpisodeResult.from_dict(old).objects == ()


@pytest.mark.parametrize("change,field", [
    ({"pixels": -1}, "objects[0].pixels"), ({"pixels": 2.5}, "objects[0].pixels"),
    ({"box": [0, 0, 1]}, "objects[0].box"), ({"box": [0, 0, "a", 1]}, "objects[0].box[2]"),
    ({"box": [0, 0, None, 1]}, "objects[0].box[2]"), ({"box_px": [0, 0, 1.5, 1]}, "objects[0].box_px[2]"),
    ({"name": 3}, "objects[0].name"), ({"role": None}, "objects[0].role"),
])
def test_a_wrong_object_field_is_an_error_naming_it(change, field):
    with pytest.raises(FieldError) as e:
        EpisodeResult.from_dict(EpisodeResult("s", 1).to_dict() | {"objects": [OBJ | change]})
    assert e.value.field == field


def test_a_missing_object_field_or_a_non_list_is_an_error():
    with pytest.raises(FieldError, match="'objects\\[0\\].pixels' is missing"):
        EpisodeResult.from_dict(EpisodeResult("s", 1).to_dict() | {"objects": [{k: v for k, v in OBJ.items()
                                                                                 if k != "pixels"}]})
    with pytest.raises(FieldError, match="'objects' must be a list"):
        EpisodeResult.from_dict(EpisodeResult("s", 1).to_dict() | {"objects": {"a": 1}})


@pytest.mark.parametrize("scene,rounds", [("open_drawer", 1), ("drawer_then_place", 2)])
def test_the_record_lists_round_ones_objects_and_the_ground_truth_is_a_task_objects_box(scene, rounds):
    """Round 1's prompt image: the affordance's box in `objects` is the ground truth's, bit for bit."""
    from sim2d3d.config import load_config
    from sim2d3d.pipeline import run_episode

    cfg = load_config([f"scene={scene}", "seed=2", "policy=expert", f"rounds={rounds}", f"render.width={W}",
                       f"render.height={H}"])
    rec = run_episode(cfg).result
    _, ep, seg = _render(scene, 2)
    task = make_task(scene)
    want = objects_in_view(seg, task.scene_objects(ep), (W, H))
    assert [(o.name, o.box_px, o.pixels) for o in rec.objects] == \
        [(o.name, o.box_px.astype(int).tolist(), o.pixels) for o in want]
    handles = [o for o in rec.objects if o.category == "handle"]
    assert len(handles) == 1 and handles[0].role == "task_object" and handles[0].box == rec.ground_truth.box
    assert EpisodeResult.from_json(rec.to_json()).objects == rec.objects


def test_each_round_lists_the_objects_its_own_prompt_image_shows():
    """Round 2 of a two-step episode (the drawer now open): its `objects` are those a fresh render of the
    state it started in shows, its affordance's box is its ground truth's, and it reads back."""
    from sim2d3d.config import load_config
    from sim2d3d.pipeline import EpisodeSession

    cfg = load_config(["scene=drawer_then_place", "seed=2", "policy=expert", "rounds=2", f"render.width={W}",
                       f"render.height={H}"])
    with EpisodeSession(cfg) as s:
        first = s.step()
        ep = s.episode
        with SceneRenderer(ep.model, width=W, height=H) as r:
            seg = r.render_all(ep.data, ep.camera, rgb=False).seg
        want = objects_in_view(seg, make_task("drawer_then_place").scene_objects(ep), (W, H))
        second = s.step()
        rec = s.finish(pictures=False).result
    got = [(o.name, o.box_px, o.pixels) for o in second.objects]
    assert got == [(o.name, o.box_px.astype(int).tolist(), o.pixels) for o in want]
    assert got != [(o.name, o.box_px, o.pixels) for o in first.objects]  # the drawer moved between them
    assert rec.rounds[0].objects == rec.objects and rec.rounds[1].objects == second.objects
    acted = [o for o in second.objects if o.box == second.ground_truth.box]
    assert acted and all(o.role == "task_object" for o in acted)
    assert EpisodeResult.from_json(rec.to_json()).rounds[1].objects == second.objects
    old = rec.to_dict() | {"schema": 4}
    old["rounds"] = [{k: v for k, v in r.items() if k != "objects"} for r in old["rounds"]]
    assert [r.objects for r in EpisodeResult.from_dict(old).rounds] == [(), ()]


def test_objects_survive_the_parquet_table(tmp_path):
    table = pytest.importorskip("sim2d3d.sweep.table")
    pytest.importorskip("pyarrow.parquet")
    recs = [EpisodeResult("s", 1, key="s/seed=1", objects=(OBJ, OBJ | {"name": "b"})),
            EpisodeResult("s", 2, key="s/seed=2")]
    table.write_table(tmp_path, recs)
    assert table.read_records(tmp_path) == recs


def test_a_scene_without_a_task_object_fails_before_anything_runs(monkeypatch):
    from sim2d3d.config import load_config
    from sim2d3d.pipeline.observe import prepare
    from sim2d3d.tasks.registry import task_class

    monkeypatch.setattr(task_class("wipe_table"), "own_objects", lambda self, ep: ())
    with pytest.raises(ValueError, match="no task object among the scene objects"):
        prepare(load_config(["scene=wipe_table", "seed=1", f"render.width={W}", f"render.height={H}"]))


def test_every_library_category_is_a_scene_category_and_a_built_object_declares_itself():
    import mujoco

    from sim2d3d.library import catalog
    from sim2d3d.tasks.scene_objects import built_object

    for name in catalog.names():
        d = catalog.load(name)
        assert {d.category, *(p.category for p in d.parts)} <= set(CATEGORIES), name
    spec = mujoco.MjSpec()
    built = catalog.build(spec, "cabinet_drawers", name="cab", pos=(0.5, 0.0, 0.0))
    model = spec.compile()
    o = built_object(model, built, "furniture")
    assert (o.name, o.category, o.role) == ("cab", built.category, "furniture")
    assert set(o.geom_ids) == set(built.geom_ids(model)) and len(o.geom_ids) > len(built.visual_geoms)
