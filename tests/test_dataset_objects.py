"""The dataset's `objects` column: each row lists the objects its image shows as the episode's own record
does (a direct run of the same seed), boxes inside the image, the part acted on has the row's gt box,
the column survives parquet, and a dataset made before the column still loads."""

from pathlib import Path

import numpy as np
import pytest

from scene_sample import SCENES as SAMPLE
from sim2d3d.config import load_config
from sim2d3d.dataset.__main__ import main
from sim2d3d.pipeline.record import rounded_list

datasets = pytest.importorskip("datasets")

SCENES = ["open_drawer", "put_in_bowl"]  # replayed by a direct run (the dataset has every sampled scene)
W, H = 160, 120
SIZE = [f"render.width={W}", f"render.height={H}"]
COMMAND = [f"scenes=[{','.join(SAMPLE)}]", "seeds=0:2", "preset=maniplvm_r1", *SIZE, "progress=false", "workers=1"]


@pytest.fixture(scope="module")
def rows(tmp_path_factory):
    out = tmp_path_factory.mktemp("ds") / "hf"
    assert main(COMMAND + [f"out={out}"]) == 0
    ds = datasets.load_dataset(str(out), cache_dir=str(tmp_path_factory.mktemp("cache")))["train"]
    return out, ds


def registered() -> list[str]:
    """The scenes of the dataset: the per-scene tests' sample (tests/scene_sample.py)."""
    return list(SAMPLE)


def _key(objects):
    return [(o["name"], o["category"], o["role"], o["pixels"]) for o in objects]


def test_a_rows_objects_are_its_episodes_record_objects(rows):
    from sim2d3d.pipeline import run_episode

    _, ds = rows
    assert len(ds) == len(registered()) * 2 * 2 and "objects" in ds.column_names
    for scene in SCENES:
        seed = next(r["seed"] for r in ds if r["scene"] == scene)
        mine = [r for r in ds if (r["scene"], r["seed"]) == (scene, seed)]
        rec = run_episode(load_config([f"scene={scene}", f"seed={seed}", "policy=expert", "policy.preset=maniplvm_r1",
                                       *mine[0]["overrides"]]), pictures=False).result
        assert rec.objects and all(r["objects"] == mine[0]["objects"] for r in mine)  # one image, one list
        got = mine[0]["objects"]
        assert _key(got) == [(o.name, o.category, o.role, o.pixels) for o in rec.objects]
        assert [rounded_list(o["box"]) for o in got] == [o.box for o in rec.objects]


def test_boxes_are_inside_the_image_and_in_the_rows_convention(rows):
    _, ds = rows
    for r in ds:
        assert r["objects"]
        for o in r["objects"]:
            x0, y0, x1, y1 = o["box"]  # continuous: an object reaching the last pixel row ends at 1000 (+ float ulp)
            assert 0 <= x0 < x1 <= 1000 + 1e-9 and 0 <= y0 < y1 <= 1000 + 1e-9 and o["pixels"] > 0
            assert r["convention"] == "pixels"  # maniplvm_r1: the preset's boxes are pixels of the image
            np.testing.assert_allclose(o["preset_box"], np.asarray(o["box"]) * [W, H, W, H] / 1000.0)


def test_the_part_acted_on_has_the_rows_gt_box(rows):
    _, ds = rows
    boxed = [r for r in ds if r["asks"] in ("box", "both")]
    assert len(boxed) == len(registered()) * 2
    for r in boxed:
        acted = [o for o in r["objects"] if o["box"] == r["gt_box"]]
        assert acted and all(o["role"] == "task_object" for o in acted), (r["id"], r["objects"])
    drawer = [o["category"] for r in boxed if r["scene"] == "open_drawer" for o in r["objects"]
              if o["box"] == r["gt_box"]]
    assert set(drawer) == {"handle"}  # the drawer's handle is what the box asks for, not the whole drawer


def test_the_column_round_trips_through_parquet_and_the_manifest_names_it(rows, tmp_path):
    import json

    import pyarrow.parquet as pq

    from sim2d3d.dataset.hf import features, write_parquet

    out, ds = rows
    assert "objects" in json.loads((out / "dataset.json").read_text())["splits"]["train"]["columns"]
    feats = features()
    table = pq.read_table(sorted((out / "data").glob("*.parquet"))[0])
    assert table.schema.field("objects").type == feats.arrow_schema.field("objects").type
    row = {k: v for k, v in ds[0].items() if k != "image"} | {"image": _png()}
    row["objects"] = [{"name": "a", "category": "mug", "role": "distractor", "box": [1.5, 2.0, 3.25, 4.0],
                       "preset_box": [0.25, 0.5, 0.5, 0.75], "pixels": 7}] + ds[0]["objects"]
    write_parquet(tmp_path / "x.parquet", [row], feats)
    assert pq.read_table(tmp_path / "x.parquet").to_pylist()[0]["objects"] == row["objects"]


def _png() -> bytes:
    from sim2d3d.dataset.rows import png_bytes

    return png_bytes(np.zeros((4, 4, 3), np.uint8))


def test_a_dataset_made_before_the_column_still_loads(rows, tmp_path):
    import pyarrow.parquet as pq

    from sim2d3d.dataset.hf import features
    from sim2d3d.train.data import load_rows

    out, ds = rows
    feats = features()
    del feats["objects"]
    old = tmp_path / "old" / "data"
    old.mkdir(parents=True)
    for p in sorted((out / "data").glob("*.parquet")):
        pq.write_table(pq.read_table(p).drop(["objects"]).cast(feats.arrow_schema), old / p.name)
    got = load_rows(Path(old).parent)
    assert "objects" not in got.column_names and len(got) == len(ds)
    assert got["gt_box"] == ds["gt_box"]
