"""`python -m sim2d3d.train.experiment out=DIR profile=smoke|full [key=value ...]`

The RLVR experiment of issue 26 (sim2d3d.train.experiment): the random-init model, the sets, five
arms (SFT all; SFT half; half + GRPO open-loop rewards; half + GRPO SimReward + format; half + GRPO
both), the sweeps (floor, arms, oracle on test and OOD), the comparison of arms 2-5, the table and
the plots, written to out=. Rerunning the same command resumes (finished stages are skipped);
stop_after=STAGE stops once that stage is done. A key not given takes its profile's value.
Exit status: 0 done, 2 bad arguments, 1 a stage failed.
"""

from __future__ import annotations

import sys

from sim2d3d.train.cli import main as script_main
from sim2d3d.train.cli import parse as parse_settings
from sim2d3d.train.experiment.run import run_experiment
from sim2d3d.train.experiment.settings import ExperimentSettings


def _run(s: ExperimentSettings) -> str:
    try:
        result = run_experiment(s)
    except RuntimeError as e:
        print(f"error: {e}", file=sys.stderr)
        raise SystemExit(1) from None
    ran = [o.name for o in result.stages if not o.skipped]
    return f"{result.out}: stages run {ran or 'none'}, {len(result.stages) - len(ran)} skipped"


def parse(argv: list[str]) -> ExperimentSettings:
    """The settings of a command line (what `main` runs; the docs' commands are checked with it);
    `--help` prints the keys and exits 0, as `main` does."""
    if any(a in ("-h", "--help") for a in argv):
        raise SystemExit(main(list(argv)))
    return parse_settings(list(argv), ExperimentSettings, ("out",))


def main(argv: list[str] | None = None) -> int:
    return script_main(argv, ExperimentSettings, _run, __doc__, ("out",))


if __name__ == "__main__":
    sys.exit(main())
