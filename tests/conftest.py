import os
from pathlib import Path

import pytest

import sim2d3d  # noqa: F401  (selects the headless GL backend before anything imports mujoco)

MENAGERIE = Path(__file__).resolve().parents[2] / "shared" / "menagerie" / "franka_emika_panda"


@pytest.fixture(scope="session")
def menagerie_dir() -> Path:
    """The menagerie Panda folder (../shared/menagerie/...); skips the test when absent."""
    env = os.environ.get("SIM2D3D_MENAGERIE")
    path = Path(env) if env else MENAGERIE
    if not (path / "panda.xml").is_file():
        pytest.skip(f"menagerie Panda not found at {path}")
    return path
