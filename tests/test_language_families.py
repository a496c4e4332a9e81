"""perturb.language for the push_to, press, open and close families (sim2d3d.perturb.language_family):
their episodes are paraphrased, not excluded, with the verbs of their own bank group and split, every
thing still named by a noun of its category, its colour and place words kept."""

from __future__ import annotations

import re

import pytest

from sim2d3d.library import catalog
from sim2d3d.perturb import language
from sim2d3d.perturb.axis import axis_rng
from sim2d3d.perturb.language_bank import bank
from sim2d3d.perturb.language_scene import library_object
from sim2d3d.tasks.library_objects import COLOUR_WORDS
from sim2d3d.tasks.registry import make_task

GROUPS = {"push_box_left_of_plate": ("push",), "press_button_by_place": ("press",),
          "open_bottom_drawer": ("open_drawer",), "close_door": ("close",)}
"""A task of each family and the bank's verb group its paraphrases draw from."""


def _words(s: str) -> list[str]:
    return re.findall(r"[a-z]+", s.lower())


@pytest.mark.parametrize("scene", sorted(GROUPS))
def test_a_paraphrase_keeps_the_verb_group_the_things_and_their_words(scene):
    b, task = bank(), make_task(scene)
    ep = task.build(5002)
    original = ep.instruction
    assert language.has_frame(task, ep)
    frame = language.frame_of(task, ep)
    for split in ("in", "out"):
        for level in (1, 2, 3):
            ep.instruction = original
            v = language.apply(task, ep, language.draw(level, axis_rng(5002, "language"), split), None)
            text = ep.instruction
            assert not v.get("excluded") and text != original and len(text) <= language.MAX_CHARS
            assert all(frame.verbs[ph] in GROUPS[scene] and verb in b.verbs[frame.verbs[ph]].of(split)
                       for ph, verb in v["verbs"].items()) and v["verbs"]
            for key, thing in frame.things.items():  # still named by a noun of its category
                obj = library_object(thing.library, task, ep)
                nouns = set(catalog.load(obj).nouns) if obj else {thing.category}
                assert any(re.search(rf"\b{re.escape(n)}\b", text.lower()) for n in nouns), (key, text)
            said = [w for w in _words(original) if w in (*COLOUR_WORDS, "left", "right", "top", "middle", "bottom")]
            assert all(w in _words(text) for w in said), (original, text)
    ep.instruction = original
