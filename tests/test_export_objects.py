"""Every round's objects in view leave the simulator: a round-2 export line lists round 2's objects (the
drawer opened in round 1), not round 1's, and a sweep's episodes.parquet keeps each round's list."""

import json

import pytest

from sim2d3d.config import load_config
from sim2d3d.export import load_prompts, main as export_main
from sim2d3d.pipeline import run_episode

SCENE, SEED = "drawer_then_place", 2
ARGS = ["rounds=2", "render.width=160", "render.height=120"]


@pytest.fixture(scope="module")
def direct():
    """The two-round episode played by the oracle (its answers are what the export replays)."""
    rec = run_episode(load_config([f"scene={SCENE}", f"seed={SEED}", "policy=oracle", *ARGS]), pictures=False).result
    assert len(rec.rounds) == 2 and all(r.objects for r in rec.rounds)
    assert rec.rounds[0].objects != rec.rounds[1].objects  # the drawer moved: the two lists differ
    return rec


def test_a_later_rounds_export_lines_list_that_rounds_objects(direct, tmp_path):
    answers = tmp_path / "answers.jsonl"
    answers.write_text(json.dumps({"scene": SCENE, "seed": SEED, "asks": "both", "round": 1,
                                   "answer": direct.rounds[0].answers[0]}) + "\n")
    for r, extra in ((1, []), (2, ["policy=replay", f"policy.replay_path={answers}"])):
        out = tmp_path / f"r{r}"
        assert export_main([f"scenes=[{SCENE}]", f"seeds=[{SEED}]", *ARGS, f"out={out}", *extra]) == 0
        items = load_prompts(out / "prompts.jsonl")
        assert [rec["round"] for rec, _ in items] == [r]
        assert items[0][0]["objects"] == [o._asdict() for o in direct.rounds[r - 1].objects]


def test_episodes_parquet_keeps_every_rounds_objects(direct, tmp_path):
    table = pytest.importorskip("sim2d3d.sweep.table")
    pytest.importorskip("pyarrow.parquet")
    rec = direct.replace(key=f"{SCENE}/seed={SEED}")
    table.write_table(tmp_path, [rec])
    (back,) = table.read_records(tmp_path)
    assert back == rec
    assert [r.objects for r in back.rounds] == [r.objects for r in direct.rounds]
