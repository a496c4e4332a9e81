"""Where the team's shared/ folder is (beside the repository, as for CI, or $SIM2D3D_MENAGERIE),
and the one way tests skip when menagerie's Panda is not there."""

import os
from pathlib import Path

import pytest

MENAGERIE_DIR = Path(
    os.environ.get("SIM2D3D_MENAGERIE")
    or Path(__file__).resolve().parents[2] / "shared" / "menagerie" / "franka_emika_panda"
)
HAVE_MENAGERIE = (MENAGERIE_DIR / "panda.xml").is_file()
needs_menagerie = pytest.mark.skipif(not HAVE_MENAGERIE, reason=f"menagerie Panda not found at {MENAGERIE_DIR}")
"""Mark for tests that need menagerie's Panda (real meshes)."""
ROBOT_KINDS = ["ours", pytest.param("menagerie", marks=needs_menagerie)]
"""Both robot kinds, for parametrising; the menagerie case skips when its folder is absent."""
