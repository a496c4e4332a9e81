"""perturb.language: level 0 is the unperturbed episode; a level changes the instruction only, keeps its
meaning (every thing still named by its category's nouns, its colour, the scene's own position words,
the step order), says positions only when true in the image, and `in` / `out` draw from disjoint banks."""

from __future__ import annotations

import re

import numpy as np
import pytest

from sim2d3d.config import load_config
from sim2d3d.library import catalog
from sim2d3d.perturb import language
from sim2d3d.perturb.axis import axis_rng
from sim2d3d.perturb.language_bank import BANK_PATH, bank, parse_bank
from sim2d3d.perturb.language_scene import library_object
from sim2d3d.pipeline.episode import run_episode
from sim2d3d.pipeline.observe import prepare
from sim2d3d.render import SceneRenderer
from sim2d3d.tasks.library_objects import COLOUR_WORDS
from sim2d3d.tasks.registry import make_task
from scene_sample import HAND_WRITTEN

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")
SMALL = ["render.width=160", "render.height=120"]
SEEDS = range(5000, 5006)  # scripts/ or a sweep checks more; these keep the file under a minute


def _record(scene, overrides):
    out = run_episode(load_config([f"scene={scene}", "seed=41", *SMALL, *overrides]), pictures=False)
    d = out.result.to_dict()
    d.pop("timings_s")
    return d


@pytest.mark.parametrize("scene", ["put_in_bowl", "press_button"])
def test_level_zero_is_the_unperturbed_record_and_a_level_changes_only_the_instruction(scene):
    plain = _record(scene, [])
    assert _record(scene, ["perturb.language=0"]) == plain
    hit = _record(scene, ["perturb.language=3"])
    (p,) = hit["perturbation"]
    assert p["axis"] == "language" and p["level"] == 3 and p["values"]["original"] == plain["instruction"]
    assert hit["instruction"] != plain["instruction"] and p["values"]["chars"] == len(hit["instruction"])
    differ = {k for k in plain if plain[k] != hit[k]}
    assert differ <= {"instruction", "perturbation", "config", "key", "config_hash"}, differ


def test_the_images_and_the_truth_are_those_of_the_unperturbed_scene():
    cfg = ["scene=place_next_to", "seed=43", *SMALL]
    base, hit = prepare(load_config(cfg)), prepare(load_config([*cfg, "perturb.language=2"]))
    try:
        for a, b in zip(base.frames, hit.frames):
            assert np.array_equal(a, b)
        assert np.array_equal(base.ground_truth.box, hit.ground_truth.box)
        assert np.array_equal(base.ground_truth.trace, hit.ground_truth.trace)
        old, new = base.episode.instruction, hit.episode.instruction
        assert old != new
        for pa, pb in zip(base.prompts, hit.prompts):  # the prompt differs by the instruction only
            assert np.array_equal(pa.image, pb.image)
            assert repr(pa.messages).replace(old, new) == repr(pb.messages) and old not in repr(pb.messages)
    finally:
        base.renderer.close()
        hit.renderer.close()


def test_every_scene_has_a_bank_entry_whose_first_plain_template_is_the_scene_sentence():
    b = bank()
    assert set(b.scenes) == set(HAND_WRITTEN)  # a declared task's frames: language_family (test_families)
    for scene, frame in b.scenes.items():
        assert make_task(scene).config.instruction == frame.template
        fills = {k: t.phrase for k, t in frame.things.items()}
        for ph, group in frame.verbs.items():
            fills[ph], fills[ph.capitalize()] = b.verbs[group].inside[0], b.verbs[group].inside[0].capitalize()
        own = frame.plain.inside[0].format(**fills)
        assert own == frame.template or own == frame.template.replace("{color_a} and", "{color_a} block and"), scene


def test_a_bad_bank_is_a_one_line_error():
    import yaml

    raw = yaml.safe_load(BANK_PATH.read_text(encoding="utf-8"))
    bad_cases = []
    overlap = {**raw, "politeness": {"in": ["Please {s}"], "out": ["Please {s}"]}}
    bad_cases.append(overlap)
    unknown = {**raw, "heldout_nouns": ["flux capacitor"]}
    bad_cases.append(unknown)
    frame = dict(raw["scenes"]["put_in_bowl"], plain={"in": ["{Put} the {thing}"], "out": ["x"]})
    bad_cases.append({**raw, "scenes": {**raw["scenes"], "put_in_bowl": frame}})
    for bad in bad_cases:
        with pytest.raises(ValueError) as e:
            parse_bank(bad)
        assert "language bank" in str(e.value) and "\n" not in str(e.value)


def _category_words(category: str, thing) -> set[str]:
    """Every noun the library (or the bank, for a thing outside it) has for `category`: an independent list."""
    words = {category, *thing.words.inside, *thing.words.held_out}
    return words | {n for o in catalog.names() if catalog.load(o).category == category for n in catalog.load(o).nouns}


def _has(text: str, phrase: str) -> bool:
    return re.search(rf"\b{re.escape(phrase)}\b", text, re.IGNORECASE) is not None


def _paraphrases(scene):
    """(episode, task, level, split, text, values) of every level and split on SEEDS (one build per seed)."""
    task = make_task(scene)
    for seed in SEEDS:
        ep = task.build(seed)
        original = ep.instruction
        for split in ("in", "out"):
            for level in (1, 2, 3):
                ep.instruction = original
                values = language.apply(task, ep, language.draw(level, axis_rng(seed, "language"), split), None)
                yield ep, task, level, split, ep.instruction, values
        ep.instruction = original


FAMILY_TASKS = ("put_apple_on_plate", "push_block_next_to_bowl", "push_block_onto_mat", "pick_up_mug",
                "press_button_by_place", "open_top_drawer", "close_drawer", "close_door", "turn_faucet_right",
                "slide_lid_shut", "insert_square_peg", "insert_peg_in_board", "wipe_spill_beside_mug",
                "wipe_juice_with_sponge")
"""Family tasks whose frames the family makes (language_family): each verb, a zone and a side relation."""
SEQUENCE_TASKS = ("put_apple_in_bowl_and_orange_on_plate",)
"""A sequence task (language_sequence: the steps' frames joined): two pick-and-place steps (the second's
things and verb renamed, {item2}, {put2})."""


def _wipe_meaning_kept(ep, original: str, text: str) -> None:
    """A wipe's paraphrase names what spilled (its kind's words), the spill's side before the reference
    (naming side) and no word of another kind of spill (no "tea towel" by a coffee spill)."""
    from sim2d3d.tasks.spill import SPILLS

    s, low = ep.state, text.lower()
    assert _has(text, s.spill), (s.spill, text)
    if s.relation:
        side = {"left_of": "left", "right_of": "right"}[s.relation]
        category = catalog.load(s.reference).category
        ref = "|".join({category, *(n for o in catalog.names() if catalog.load(o).category == category
                                    for n in catalog.load(o).nouns)})
        assert re.search(rf"\b{s.spill}\b.*\b{side}\b.*\b({ref})\b", low), text
    others = {w for k in SPILLS for w in k.split()} - set(s.spill.split()) - set(original.lower().split())
    assert not any(_has(text, w) for w in others), (others, text)


def _first_at(text: str, words) -> int:
    """Where the first of `words` (whole words) is in `text` (len(text) when none is)."""
    return min([m.start() for w in words for m in re.finditer(rf"\b{re.escape(w)}\b", text, re.IGNORECASE)]
               or [len(text)])


@pytest.mark.parametrize("scene", [*sorted(bank().scenes), *FAMILY_TASKS, *SEQUENCE_TASKS])
def test_a_paraphrase_keeps_the_meaning_and_its_split(scene):
    b = bank()
    out_words = {w for p in (b.politeness, b.lead, b.trail, b.on_table) for w in p.held_out}
    for ep, task, level, split, text, v in _paraphrases(scene):
        frame = language.frame_of(task, ep)
        original = v["original"]
        assert text != original and len(text) <= language.MAX_CHARS and '"' not in text
        placed = (v["position"] or {}).get("thing")
        for key, thing in frame.things.items():  # every thing still named by a noun of its category
            category = (catalog.load(library_object(thing.library, task, ep)).category
                        if thing.library else thing.category)
            assert any(_has(text, w) for w in _category_words(category, thing)), (key, text)
        dropped = (v["position"] or {}).get("colour_dropped", "")
        colours = lambda s: [w for w in re.findall(r"[a-z]+", s.lower()) if w in COLOUR_WORDS]
        assert sorted(colours(text) + dropped.split()) == sorted(colours(original)), (original, text)
        for word in ("left", "right", "top", "middle", "bottom"):  # the scene's own position words stay
            if _has(original, word):
                assert _has(text, word), (original, text)
        if scene == "put_both_in_bowl" and not placed:  # the first named block stays first
            a, bb = colours(original)[:2]
            assert text.lower().index(f" {a} ") < text.lower().index(f" {bb} ")
        if scene in SEQUENCE_TASKS:  # every step's thing moved is named, in step order
            moved = [t for t in frame.things.values() if t.role == "task_object"]
            at = [_first_at(text, _category_words(catalog.load(t.library).category if t.library else t.category, t))
                  for t in moved]
            assert len(moved) == len(task.steps) and at == sorted(at) and at[-1] < len(text), (original, text)
        if scene == "drawer_then_place":  # the drawer is opened first, then the block put in it
            block = min(m.start() for n in _category_words("block", frame.things["object"])
                        for m in re.finditer(rf"\b{n}\b", text.lower()))
            assert text.lower().index("drawer") < block, text
        parts = {"template": (frame.plain if level == 1 else frame.reordered).of(split),
                 "politeness": b.politeness.of(split)}
        for key, allowed in parts.items():
            assert v[key] in allowed, (key, v[key], split)
        for ph, verb in v["verbs"].items():
            assert verb in b.verbs[frame.verbs[ph]].of(split)
        assert all(c in (*b.lead.of(split), *b.trail.of(split)) for c in v["clauses"])
        if v["position"]:
            assert v["position"]["pattern"] in b.positions[v["position"]["relation"]].of(split)
        for key, noun in v["nouns"].items():
            held = noun in b.heldout_nouns or noun in frame.things[key].words.held_out
            assert (not held if split == "in" else held) or _has(original, noun), (key, noun, split)
        if split == "in":
            assert not any(w.strip() in text for w in out_words if len(w.strip()) > 8)
        if getattr(task, "family", "") == "wipe":
            _wipe_meaning_kept(ep, original, text)
        if getattr(task, "language_verb", "put") == "push":  # a push never lifts: no "pick up", no "put"
            assert not _has(text, "pick up") and not _has(text, "put") and not _has(text, "place"), text
        # a particle verb takes no pronoun after its particle ("pick up it")
        assert not re.search(r"\b(pick|take|lift|push|pull|swing|slide|wipe|mop) (up|in|down|shut|open|out) it\b", text), text


def _centroid_x(seg, geom_ids):
    cols = np.nonzero(np.isin(seg, geom_ids))[1]
    return float(cols.mean()) if len(cols) else np.nan


@pytest.mark.parametrize("scene", ["put_in_bowl", "place_next_to", "insert_round_peg", "put_both_in_bowl",
                                   "press_button"])
def test_a_position_is_true_in_the_image_and_of_no_other_object_of_its_category(scene):
    task, said = make_task(scene), 0
    for seed in range(5000, 5006):
        ep = task.build(seed)
        v = language.apply(task, ep, language.draw(3, axis_rng(seed, "language"), "in"), None)
        p = v["position"]
        if not p:
            continue
        said += 1
        objects = task.scene_objects(ep)
        thing = bank().scenes[scene].things[p["thing"]]
        (named,) = [o for o in objects if o.name == thing.name or (not thing.name and o.role == thing.role
                                                                    and o.category == thing.category)]
        peers = [o for o in objects if o.category == named.category and o.name != named.name]
        if p["relation"] in ("left", "right"):
            with SceneRenderer(ep.model, width=160, height=120) as r:
                seg = r.segmentation(ep.data, ep.camera)
            xs = [_centroid_x(seg, o.geom_ids) for o in peers if np.isfinite(_centroid_x(seg, o.geom_ids))]
            mine = _centroid_x(seg, named.geom_ids)
            assert xs and (mine < min(xs) if p["relation"] == "left" else mine > max(xs)), (seed, p)
        else:
            base = ep.data.xpos[ep.model.body(ep.robot.root_body).id, :2]
            dist = lambda o: np.hypot(*(ep.data.xpos[ep.model.geom_bodyid[list(o.geom_ids)]].mean(0)[:2] - base))
            others = [dist(o) for o in peers]
            assert (dist(named) < min(others) if p["relation"] == "near" else dist(named) > max(others)), (seed, p)
    assert said >= 1  # each of these scenes has look-alikes: some seed says a position


def test_levels_grow_on_the_same_draws_and_are_deterministic():
    task = make_task("put_in_bowl")
    ep = task.build(5003)
    original = ep.instruction
    records = []
    for level in (1, 2, 3, 3):
        ep.instruction = original
        records.append(language.apply(task, ep, language.draw(level, axis_rng(5003, "language")), None))
        records[-1]["text"] = ep.instruction
    one, two, three, again = records
    assert three == again
    for key in ("verbs", "nouns", "politeness"):
        assert one[key] == two[key] == three[key]
    assert two["template"] == three["template"]
    assert set(two["clauses"]) <= set(three["clauses"]) and len(three["clauses"]) == 2
    assert len(one["text"]) < len(two["text"])


def test_a_scene_with_its_own_template_is_refused_in_one_line():
    from sim2d3d.tasks.registry import task_class

    cls = task_class("put_in_bowl")
    task = cls(cls.config_class(instruction="Drop the {color} block into the {bowl} now"))
    ep = task.build(5000)
    with pytest.raises(ValueError) as e:
        language.apply(task, ep, language.draw(1, axis_rng(5000, "language")), None)
    assert "perturb.language" in str(e.value) and "\n" not in str(e.value)


def test_a_sequence_naming_more_things_than_a_paraphrase_draws_for_has_no_frame():
    """The three-step task names five things (language.MAX_THINGS = 4): recorded excluded, its instruction kept."""
    task = make_task("put_block_on_coaster_press_button_and_close_drawer")
    ep = task.build(5000)
    said = ep.instruction
    assert not language.has_frame(task, ep)
    values = language.apply(task, ep, language.draw(2, axis_rng(5000, "language")), None)
    assert values["excluded"] is True and ep.instruction == said == values["original"]


def test_a_task_the_bank_cannot_paraphrase_keeps_its_instruction_and_is_excluded(monkeypatch):
    from sim2d3d.families.pick_up import PickUpTask
    from sim2d3d.tasks.registry import make_task, scene_names

    monkeypatch.delattr(PickUpTask, "language_frame")  # a family that gives no frame (a new one, say)
    no_frame = [s for s in scene_names() if s.startswith("pick_up")
                and not language.has_frame(make_task(s), make_task(s).build(5000))]
    assert no_frame
    rec = _record(no_frame[0], ["perturb.language=2"])
    assert rec["failure"] != "error"  # an episode, not a crash: a robustness table leaves it out and counts it
    (p,) = rec["perturbation"]
    assert p["axis"] == "language" and p["values"]["excluded"] is True and "no paraphrases" in p["values"]["reason"]
    assert rec["instruction"] == p["values"]["original"] == _record(no_frame[0], [])["instruction"]
