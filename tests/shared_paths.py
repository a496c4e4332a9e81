"""Where the team's shared/ folder is: beside the repository (as for CI), or $SIM2D3D_MENAGERIE."""

import os
from pathlib import Path

MENAGERIE_DIR = Path(
    os.environ.get("SIM2D3D_MENAGERIE")
    or Path(__file__).resolve().parents[2] / "shared" / "menagerie" / "franka_emika_panda"
)
HAVE_MENAGERIE = (MENAGERIE_DIR / "panda.xml").is_file()
