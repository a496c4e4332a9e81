"""Every axis at once: the axes compose (each in AXES order, each seeing the ones before it), the record
lists them in that order, and the oracle still succeeds; appearance then language on open_door (whose
template has no colour field) paraphrases without naming a colour the door no longer has."""

from __future__ import annotations

import pytest

from sim2d3d.config import load_config
from sim2d3d.perturb.levels import AXES
from sim2d3d.perturb.registry import implemented
from sim2d3d.pipeline.episode import run_episode
from scene_sample import SCENES

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


def _all_axes(level: int) -> list[str]:
    return [f"perturb.{a}={level}" for a in implemented()]


@pytest.mark.parametrize("scene", SCENES)
def test_every_axis_at_once_composes_and_the_oracle_succeeds(scene):
    cfg = load_config([f"scene={scene}", "seed=5061", "policy=oracle", "render.width=320", "render.height=240",
                       *_all_axes(2)])
    rec = run_episode(cfg, pictures=False).result
    assert [p["axis"] for p in rec.perturbation] == [a for a in AXES if a in implemented()]
    assert rec.failure.value != "error", rec.failure_detail
    assert rec.success, (scene, rec.failure, rec.failure_detail)


def test_appearance_then_language_on_open_door_names_no_stale_colour():
    if not {"appearance", "language"} <= set(implemented()):
        pytest.skip("needs the appearance and language axes")
    for seed in (5060, 5061, 5062):
        cfg = load_config(["scene=open_door", f"seed={seed}", "render.width=160", "render.height=120",
                           "perturb.appearance=2", "perturb.language=1"])
        rec = run_episode(cfg, pictures=False).result
        by_axis = {p["axis"]: p["values"] for p in rec.perturbation}
        new = by_axis["appearance"]["objects"][0]["to"]
        old = by_axis["appearance"]["objects"][0]["from"]
        assert by_axis["language"].get("dropped_colour") == new
        assert new in by_axis["language"]["original"]
        assert f"{old} door" not in rec.instruction and f"{new} door" not in rec.instruction
