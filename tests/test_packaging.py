"""A non-editable install works: assets/ and scenes/ ship inside the wheel and scenes load from it."""

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_wheel_ships_the_data_and_a_scene_builds_from_the_installed_copy(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(".git", "build", "*.egg-info", "outputs", "__pycache__",
                                                               ".pytest_cache", ".hypothesis"))
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", str(src), "-w", str(tmp_path / "dist")],
                   check=True, capture_output=True)
    wheel = next((tmp_path / "dist").glob("sim2d3d-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    for needed in ("sim2d3d/_data/assets/panda/panda.xml", "sim2d3d/_data/assets/tabletop/tabletop.xml",
                   "sim2d3d/_data/scenes/wipe_table/scene.xml", "sim2d3d/_data/scenes/wipe_table/task.py"):
        assert needed in names
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(wheel)],
                   check=True, capture_output=True)
    code = (
        "import sim2d3d, sim2d3d.paths as p; from sim2d3d.tasks.registry import make_task, scene_names;"
        "print(p.scenes_dir()); ep = make_task('wipe_table').build(0); print(scene_names(), ep.model.nbody)"
    )
    env = dict(os.environ, PYTHONPATH=str(target))
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, check=True, capture_output=True, text=True)
    assert str(target) in out.stdout.splitlines()[0]
    assert "wipe_table" in out.stdout
