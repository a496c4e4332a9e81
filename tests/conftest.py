from pathlib import Path  # noqa: F401

import pytest

import sim2d3d  # noqa: F401  (selects the headless GL backend before anything imports mujoco)

from shared_paths import HAVE_MENAGERIE, MENAGERIE_DIR


@pytest.fixture(scope="session")
def menagerie_dir() -> Path:
    """The menagerie Panda folder (../shared/menagerie/...); skips the test when absent."""
    if not HAVE_MENAGERIE:
        pytest.skip(f"menagerie Panda not found at {MENAGERIE_DIR}")
    return MENAGERIE_DIR
