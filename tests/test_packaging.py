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
    # the project's own files only: never the virtual environment (GBs, e.g. a CUDA torch) or build leftovers
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(".git", ".venv", "venv", "build", "*.egg-info", "outputs",
                                                               "__pycache__", ".pytest_cache", ".hypothesis", ".mypy_cache",
                                                               ".ruff_cache"))
    assert sum(f.stat().st_size for f in src.rglob("*") if f.is_file()) < 200e6, "the copy holds more than the project"
    subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", str(src), "-w", str(tmp_path / "dist")],
                   check=True, capture_output=True)
    wheel = next((tmp_path / "dist").glob("sim2d3d-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    for needed in ("sim2d3d/_data/assets/panda/panda.xml", "sim2d3d/_data/assets/tabletop/tabletop.xml",
                   "sim2d3d/_data/scenes/wipe_table/scene.xml", "sim2d3d/_data/scenes/wipe_table/task.py",
                   "sim2d3d/html_report/template.html", "sim2d3d/html_report/report.js",
                   "sim2d3d/_data/assets/objects/bowl_blue/object.yaml"):
        assert needed in names
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(wheel)],
                   check=True, capture_output=True)
    code = (
        "import sim2d3d, sim2d3d.paths as p; from sim2d3d.tasks.registry import make_task, scene_names;"
        "print(p.scenes_dir()); ep = make_task('wipe_table').build(0); print(scene_names(), ep.model.nbody);"
        "import mujoco; from sim2d3d.library import catalog; s = mujoco.MjSpec(); catalog.build(s, 'mug_red');"
        "print('library', len(catalog.names()), s.compile().ngeom)"
    )
    env = dict(os.environ, PYTHONPATH=str(target))
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, check=True, capture_output=True, text=True)
    assert str(target) in out.stdout.splitlines()[0]
    assert "wipe_table" in out.stdout
    assert int(out.stdout.split("library ")[1].split()[0]) >= 25  # the object library ships and builds


def _readme_quick_start() -> list[str]:
    """The commands of the README's quick-start code blocks."""
    text = (ROOT / "README.md").read_text()
    section = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    blocks = section.split("```bash\n")[1:]
    return [b.split("```", 1)[0].strip() for b in blocks]


def test_ci_runs_the_readme_test_command_and_both_run_from_the_venv():
    install, test = _readme_quick_start()
    for command, module in ((install, "sim2d3d.run"), (test, "pytest")):
        setup, run = command.split(" && ")
        assert setup.startswith("bash scripts/setup.sh") and run.startswith(f".venv/bin/python -m {module}")
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()
    assert ci[-1] == test
    assert ".venv" in (ROOT / ".gitignore").read_text().split()
    assert subprocess.run(["bash", "-n", str(ROOT / "scripts" / "setup.sh")]).returncode == 0
