"""Two dataset runs into one folder at once (two splits, as the README's layout has it): neither
crashes and DIR/dataset.json keeps both splits; a second run of the same split is refused in one line."""

import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from sim2d3d.dataset import staging as stg

ROOT = Path(__file__).resolve().parents[1]


def _identity(split: str) -> dict:
    return {"split": split, "format": "sharerobot", "scenes": ["wipe_table"], "seeds": ["0"]}


def test_concurrent_manifest_updates_keep_every_split(tmp_path):
    """Many writers begin and finish their split at once: each entry is there, complete (the shared
    temporary name made os.replace fail, and read-change-write lost the other writer's entry)."""
    splits = [f"s{i}" for i in range(24)]
    errors, barrier = [], threading.Barrier(len(splits))

    def one(split):
        try:
            barrier.wait()
            for _ in range(3):
                stg.begin(tmp_path, _identity(split))
            stg.finish(tmp_path, split, {"rows": 1, "skipped": [], "files": []})
        except BaseException as e:  # noqa: BLE001
            errors.append(f"{split}: {type(e).__name__}: {e}")

    threads = [threading.Thread(target=one, args=(s,)) for s in splits]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors[:3]
    manifest = json.loads((tmp_path / stg.MANIFEST).read_text())
    assert sorted(manifest["splits"]) == sorted(splits)
    assert all(e["complete"] for e in manifest["splits"].values())
    assert not [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")]


def test_a_second_run_of_the_same_split_is_refused_while_the_first_writes(tmp_path):
    with stg.split_lock(tmp_path, "train"):
        with pytest.raises(RuntimeError, match="another dataset run is writing split=train"):
            with stg.split_lock(tmp_path, "train"):
                pass
        with stg.split_lock(tmp_path, "val"):  # another split goes ahead
            pass
    with stg.split_lock(tmp_path, "train"):  # released
        pass


@pytest.mark.parametrize("text", ['{"splits": 5}', "[]", '{"splits": {"train": 3}}', '{"splits": {"train": {}}}'])
def test_a_manifest_of_another_shape_is_one_line(tmp_path, text):
    (tmp_path / stg.MANIFEST).write_text(text)
    with pytest.raises(stg.DatasetMismatch, match="not a dataset manifest"):
        stg.begin(tmp_path, _identity("train"))


def test_two_splits_written_at_once_into_one_folder(tmp_path):
    """The README's layout, typed as two commands started together: both rc 0, both splits in dataset.json."""
    base = [sys.executable, "-m", "sim2d3d.dataset", "scenes=wipe_table", "seeds=0:2", "format=sharerobot",
            "render.width=64", "render.height=64", "workers=1", "progress=false", f"out={tmp_path}"]
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    procs = [subprocess.Popen(base + [f"split={s}"], cwd=ROOT, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for s in ("train", "val")]
    outs = [p.communicate(timeout=600) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [o[1][-2000:] for o in outs]
    manifest = json.loads((tmp_path / stg.MANIFEST).read_text())
    assert sorted(manifest["splits"]) == ["train", "val"]
    assert all(e["complete"] and e["rows"] > 0 for e in manifest["splits"].values())
    for split in ("train", "val"):
        assert len(json.loads((tmp_path / f"{split}_trajectory.json").read_text())) == 2
