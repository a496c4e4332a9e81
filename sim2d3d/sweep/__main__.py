"""`python -m sim2d3d.sweep scenes=[a,b]|all seeds=0:50 policy=oracle workers=2 out=DIR [key=[v1,v2] ...]`

Runs every scene x seed x swept value; rerunning the same command resumes: finished episodes are
skipped, an episode whose worker died or hung (an `error` / `timeout` record marked run.lost) is run
again until it has had max_attempts tries (an exception inside an episode is its record: not retried),
and episodes.jsonl keeps one record per episode. Sweep keys:

  scenes=all|NAME|[A,B]     seeds=a:b|a:b:step|N|[s1,s2]     workers=N (0: CPUs)     out=DIR
  backend=local|ray         ray.address=auto (join a cluster; default: start a local instance)
  ray.num_cpus=N            sample_images=N (per scene)      video=true (for the samples)
  episode_timeout_s=S       max_attempts=N (>= 1, default 3) inference=auto|worker|main
  batch_size=N              concurrency=N
  imports=[module,...]      progress=false                   plots=false    start_method=spawn|forkserver
  report=true (also DIR/report/report.html: python -m sim2d3d.report)

Every other key=value is a RunConfig override (see `python -m sim2d3d.run --help`); a list value
sweeps over its items, e.g. policy.noise_px=[0,5,10,20,40]. perturb=suite sweeps every implemented
perturbation axis at levels 1-3 against level 0 on the same seeds (level 0 once per seed, shared);
perturb=suite:camera,light a subset of the axes, perturb=suite@3 (suite:camera@2,3) of the
levels; perturb.<axis>=[0,1,2,3] one axis.

  python -m sim2d3d.sweep summarize DIR     remake summary.csv / summary.md / plots from DIR/episodes.jsonl

Writes DIR/episodes.jsonl, summary.csv, summary.md, correlations.csv, subgoals.csv, *.png, episodes/<key>/ (samples);
a sweep of policy.error_px or policy.noise_px also tolerance.csv / tolerance.png (the 50% crossing per scene
x error family, see sim2d3d.sweep.tolerance); a sweep of perturbations robustness.csv / robustness_axes.csv /
robustness.png (each axis and level against level 0, see sim2d3d.sweep.robustness).
Exit status: 0 done, 2 bad arguments, 130 interrupted (rerun to resume).
"""

from __future__ import annotations

import sys


def parse(argv: list[str]):
    """A command line checked, nothing run: the SweepPlan of a sweep, or `("summarize", DIR)`; a
    ConfigError says in one line what is wrong (`main` runs what it returns)."""
    from sim2d3d.config import ConfigError

    argv = [a for a in argv if a not in ("-h", "--help")]
    if argv[:1] == ["summarize"]:
        if len(argv) != 2:
            raise ConfigError("usage: python -m sim2d3d.sweep summarize DIR")
        return "summarize", argv[1]
    from sim2d3d.config.keys import check_repeated, check_text
    from sim2d3d.sweep.config import make_plan

    check_text(argv)
    check_repeated(argv, "sweep")
    return make_plan(argv)


def _summarize(folder: str) -> int:
    from sim2d3d.config.paths import in_dir
    from sim2d3d.sweep.store import EPISODES, load_records
    from sim2d3d.sweep.summary import load_swept_keys, write_summaries

    records = load_records(in_dir(folder, "summarize", holds=EPISODES, sep=" ") / EPISODES)  # ValueError: not a record
    try:
        paths = write_summaries(folder, records.values(), load_swept_keys(folder))
    except OSError as e:
        print(f"error: summarize {folder}: cannot write the summaries ({e.strerror or e})", file=sys.stderr)
        return 1
    print(paths["summary_md"].read_text())
    return 0


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        return 0 if argv else 2
    from sim2d3d.config import ConfigError
    from sim2d3d.sweep.store import ManifestMismatch

    try:
        plan = parse(argv)
        if isinstance(plan, tuple):
            return _summarize(plan[1])
        from sim2d3d.sweep.runner import run_sweep

        result = run_sweep(plan)
    except (ConfigError, ManifestMismatch, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except RuntimeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    if result.interrupted:
        return 130
    md = f"{result.out}/summary.md"
    retried = f" ({result.retried} retried: their worker had died or hung)" if result.retried else ""
    print(f"{result.ran} episodes run{retried}, {result.skipped} already done, {result.total} in the sweep "
          f"({result.wall_s:.1f} s, {result.workers} workers, inference in {result.mode}); see {md}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
