"""The RLVR experiment of issue 26: `python scripts/experiment_rlvr.py out=DIR profile=smoke|full [key=value ...]`
(the same as `python -m sim2d3d.train.experiment`; see docs/experiment_rlvr.md)."""

import sys

from sim2d3d.train.experiment.__main__ import main, parse  # noqa: F401 (parse: the docs' command check)

if __name__ == "__main__":
    sys.exit(main())
