"""perturb.appearance: level 0 is the unperturbed episode; a level changes the target's drawn colour
(and material) and the instruction's words for it, nothing else; the new colour is unambiguous; the
held-out split draws only held-out colours; a repaint is what building in that colour draws."""

from __future__ import annotations

import re

import cv2
import mujoco
import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.library import catalog
from sim2d3d.perturb import appearance
from sim2d3d.perturb.appearance_colours import EXTRA, HELD_OUT, MIN_DELTA_E, NEAREST_K, delta_e, lab, lightness
from sim2d3d.perturb.appearance_paint import Paint, repaint, texture_id, texture_rgb
from sim2d3d.perturb.appearance_scenes import FAMILY_PLANS, PLANS, plan_for
from sim2d3d.perturb.axis import axis_rng
from sim2d3d.pipeline.episode import run_episode
from sim2d3d.pipeline.observe import build_for, make_task_for, prepare
from sim2d3d.tasks.registry import make_task, scene_names
from scene_sample import HAND_WRITTEN, SCENES
from sim2d3d.tasks import palette
from sim2d3d.tasks.scene_objects import CATEGORIES

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")
SMALL = ["render.width=160", "render.height=120"]


def _record(overrides, size=SMALL):
    out = run_episode(load_config([*size, *overrides]), pictures=False)
    d = out.result.to_dict()
    d.pop("timings_s")
    return d


@pytest.mark.parametrize("scene", ["put_in_bowl", "open_drawer"])
def test_level_zero_is_the_unperturbed_record(scene):
    plain = _record([f"scene={scene}", "seed=41"])
    zero = _record([f"scene={scene}", "seed=41", "perturb.appearance=0", "perturb.split=out"])
    assert zero == plain and zero["perturbation"] == []


def _words(s: str) -> list[str]:
    return re.findall(r"[a-z]+", s.lower())


def test_every_scene_has_a_plan():
    """A hand-written scene has its own; a declared task its family's."""
    assert set(PLANS) == set(HAND_WRITTEN)
    assert all(make_task(n).family in FAMILY_PLANS for n in scene_names() if n not in HAND_WRITTEN)


def _changed_materials(m0, m) -> set[str]:
    """The materials of `m` whose colour, shading, texture binding or texture bytes differ from `m0`'s."""
    out = set()
    for k in range(m.nmat):
        fields = ("mat_rgba", "mat_texid", "mat_specular", "mat_shininess", "mat_reflectance")
        if any(not np.array_equal(getattr(m0, f)[k], getattr(m, f)[k]) for f in fields):
            out.add(m.material(k).name)
        tex = texture_id(m0, k)
        if tex >= 0:
            lo = int(m.tex_adr[tex])
            hi = lo + int(m.tex_height[tex] * m.tex_width[tex] * m.tex_nchannel[tex])
            if not np.array_equal(m0.tex_data[lo:hi], m.tex_data[lo:hi]):
                out.add(m.material(k).name)
    return out


def _check_level(scene: str, split: str) -> None:
    base = prepare(load_config([f"scene={scene}", "seed=5007", *SMALL]))
    hit = prepare(load_config([f"scene={scene}", "seed=5007", *SMALL, "perturb.appearance=3",
                               f"perturb.split={split}"]))
    try:
        ep0, ep = base.episode, hit.episode
        (p,) = ep.perturbation
        objects = p.values["objects"]
        assert p.axis == "appearance" and p.level == 3 and p.values["bank"] == {"in": "extra", "out": "held_out"}[split]
        # the same scene: poses, geoms, segmentation, depth, ground truth
        assert np.array_equal(ep0.data.qpos, ep.data.qpos) and np.array_equal(ep0.model.geom_matid, ep.model.geom_matid)
        assert np.array_equal(base.frames.seg, hit.frames.seg) and np.array_equal(base.frames.depth, hit.frames.depth)
        assert np.array_equal(base.ground_truth.box, hit.ground_truth.box)
        assert np.array_equal(base.ground_truth.trace, hit.ground_truth.trace)
        # only the recorded materials changed, and the image only on and about their geoms
        painted = {name for o in objects for name in o["materials"]}
        assert _changed_materials(ep0.model, ep.model) == painted, scene
        geoms = [g for g in range(ep.model.ngeom) if ep.model.geom_matid[g] >= 0
                 and ep.model.material(int(ep.model.geom_matid[g])).name in painted]
        near = cv2.dilate(np.isin(hit.frames.seg, geoms).astype(np.uint8), np.ones((5, 5), np.uint8)) > 0
        changed = np.any(base.frames.rgb != hit.frames.rgb, axis=2)
        assert changed.any() and changed[near].sum() >= 0.95 * changed.sum(), scene
        # the instruction names the new colour(s), and only its words for the target changed
        words0, words = set(_words(ep0.instruction)), set(_words(ep.instruction))
        new = {o["to"] for o in objects}
        assert new <= set(EXTRA if split == "in" else HELD_OUT) and new <= words, (scene, ep.instruction)
        assert words - words0 <= new | {o["material"] for o in objects}, (scene, ep0.instruction, ep.instruction)
        # gone: the old colour and material words; a button named by place ("left red button") needs it no more
        assert words0 - words <= {o["from"] for o in objects} | {"wooden", "ceramic", "cardboard", "left", "right"}
        for o in objects:
            assert o["category"] in CATEGORIES and o["delta_e"] >= MIN_DELTA_E and o["to"] != o["from"]
    finally:
        base.renderer.close()
        hit.renderer.close()


@pytest.mark.parametrize("split", ["in", "out"])
def test_a_level_changes_the_targets_colour_and_words_only(split):
    """Every scene at level 3: same poses, segmentation, depth, ground truth; only the target's materials
    and the image on it change; the instruction names the recorded new colour and loses only the old words."""
    for scene in SCENES:
        _check_level(scene, split)


def test_the_new_colour_avoids_same_category_objects_and_the_reference():
    """Over seeds of the scenes with decoys, no avoided colour (decoys, references, the other target) is taken."""
    for scene in ("put_in_bowl", "put_both_in_bowl", "insert_round_peg", "press_button"):
        for seed in range(5010, 5013):
            task = make_task_for(load_config([f"scene={scene}"]))
            plan = plan_for(task, build_for(task, load_config([f"scene={scene}", f"seed={seed}"])))
            for level in (1, 2, 3):
                ep = build_for(task, load_config([f"scene={scene}", f"seed={seed}", f"perturb.appearance={level}"]))
                objs = ep.perturbation[0].values["objects"]
                taken = []
                for t, o in zip(plan.targets, objs):
                    rgb = palette.COLORS.get(o["to"]) or EXTRA.get(o["to"])
                    for name, other in (*t.avoid, *taken, (t.colour, t.rgb)):
                        assert o["to"] != name and delta_e(rgb, other) >= MIN_DELTA_E, (scene, seed, o, name)
                    taken.append((o["to"], rgb))
                if scene == "press_button":  # the named button's colour is unique in the row: named by colour
                    assert ep.state.colors.count(objs[0]["to"]) == 1
                    assert f"the {objs[0]['to']} button" in ep.instruction


def test_each_plan_rebuilds_the_materials_the_scene_built():
    """A plan's materials are those the scene built: the texture each generates is the model's bytes
    (a plain one: the model's rgba), for every scene's targets."""
    for scene in SCENES:
        cfg = load_config([f"scene={scene}", "seed=5003"])
        task = make_task_for(cfg)
        ep = build_for(task, cfg)
        m = ep.model
        for t in plan_for(task, ep).targets:
            for p in t.paints:
                mat = m.material(p.material).id
                tex = texture_id(m, mat)
                if p.built.texture is None:
                    assert tex < 0 and np.allclose(m.mat_rgba[mat], p.built.rgba), (scene, p.material)
                else:
                    h, w = int(m.tex_height[tex]), int(m.tex_width[tex])
                    ours = m.tex_data[m.tex_adr[tex]:m.tex_adr[tex] + h * w * 3].reshape(h, w, 3)
                    assert np.array_equal(texture_rgb(p.built), ours), (scene, p.material)


def _built(obj="block_red", rgba=None):
    spec = mujoco.MjSpec()
    catalog.build(spec, obj, name="b", pos=(0, 0, 0), rgba=rgba)
    return spec.compile()


def test_a_repaint_is_what_building_in_that_colour_draws():
    lib = catalog.load("block_natural").visual[0].material
    for start in (None, (*palette.COLORS["red"], 1.0)):  # the library's own colour, a palette tint
        model, teal = _built("block_natural", start), _built("block_natural", (*EXTRA["teal"], 1.0))
        built = lib if start is None else catalog.tinted_material(lib, start)
        assert repaint(model, Paint("b/material0", built, lib), EXTRA["teal"]) == "wooden"
        assert np.array_equal(model.tex_data, teal.tex_data) and np.array_equal(model.mat_rgba, teal.mat_rgba)
    paint = Paint("b/material0", catalog.load("block_red").visual[0].material)
    plastic = _built()
    assert repaint(plastic, paint, EXTRA["teal"], "plastic") == "plastic"
    m = plastic.material("b/material0").id
    assert (plastic.mat_texid[m] == -1).all() and np.allclose(plastic.mat_rgba[m, :3], EXTRA["teal"])
    metal, before = _built(), _built()
    assert repaint(metal, paint, HELD_OUT["olive"], "metal") == "metal"
    assert not np.array_equal(metal.tex_data, before.tex_data) and metal.mat_specular[m] > before.mat_specular[m]
    with pytest.raises(ValueError):
        repaint(_built(), paint._replace(built=paint.built._replace(texture="fabric")), EXTRA["teal"], "plastic")


def test_lab_matches_opencv_and_levels_draw_the_same():
    rgb = np.array([palette.COLORS[k] for k in palette.COLORS] + list(HELD_OUT.values()), np.float32)
    theirs = cv2.cvtColor(rgb[None], cv2.COLOR_RGB2Lab)[0]
    ours = np.array([lab(c) for c in rgb])
    assert np.abs(ours - theirs).max() < 0.6
    draws = [appearance.draw(k, axis_rng(9, "appearance")) for k in (1, 2, 3)]
    assert draws[0]["u"] == draws[1]["u"] == draws[2]["u"]
    assert [d["bank"] for d in draws] == ["palette", "palette", "extra"] and draws[2]["material_swap"] == "plastic"
    assert all(appearance.draw(k, axis_rng(9, "appearance"), "out")["bank"] == "held_out" for k in (1, 2, 3))


def test_level_one_is_near_in_lightness_and_the_splits_do_not_meet():
    """Level 1 takes one of the NEAREST_K allowed colours nearest the old lightness; in-domain levels never
    draw a held-out colour, the out split draws only held-out ones (every level)."""
    assert not set(HELD_OUT) & (set(EXTRA) | set(palette.COLORS)) and not set(EXTRA) & set(palette.COLORS)
    for seed in range(5020, 5026):
        for split in ("in", "out"):
            for level in (1, 2, 3):
                cfg = load_config(["scene=put_in_bowl", f"seed={seed}", f"perturb.appearance={level}",
                                   f"perturb.split={split}"])
                ep = build_for(make_task_for(cfg), cfg)
                (o,) = ep.perturbation[0].values["objects"]
                assert (o["to"] in HELD_OUT) == (split == "out"), (seed, split, level, o)
                if level == 1 and split == "in":
                    task = make_task_for(cfg)
                    t = plan_for(task, build_for(task, load_config(["scene=put_in_bowl", f"seed={seed}"]))).targets[0]
                    near = [t.rgb, *(r for _, r in t.avoid)]
                    ok = [k for k in task.config.colors if k != t.colour and k not in {n for n, _ in t.avoid}
                          and all(delta_e(palette.COLORS[k], r) >= MIN_DELTA_E for r in near)]
                    gaps = sorted(abs(lightness(palette.COLORS[k]) - lightness(t.rgb)) for k in ok)
                    assert abs(o["delta_lightness"]) <= gaps[min(NEAREST_K, len(gaps)) - 1] + 0.01


def test_an_instruction_that_cannot_name_the_colour_is_refused():
    cfg = load_config(["scene=put_in_bowl", "seed=5001", "perturb.appearance=2",
                       "scene.instruction=Put the block in the {bowl}"])
    with pytest.raises(ValueError, match="does not name"):
        build_for(make_task_for(cfg), cfg)


def test_oracle_and_expert_succeed_at_the_top_level():
    """(The oracle at the default image size: a 160 px image is too coarse for its press, perturbed or not.)"""
    for scene, policy in (("put_in_bowl", "expert"), ("press_button", "oracle")):
        r = _record([f"scene={scene}", "seed=5004", f"policy={policy}", "perturb.appearance=3"], size=[])
        assert r["success"] and r["perturbation"][0]["values"]["objects"][0]["to"] in EXTRA
