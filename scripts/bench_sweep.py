"""Benchmark: oracle sweep throughput (episodes/hour) with 1 and 2 local workers, and the scaling ratio.

    python3 scripts/bench_sweep.py [seeds=0:40] [scenes=[wipe_table]] [workers=1,2] [any sweep / RunConfig key=value]

Each worker count runs the same episodes into a fresh temporary folder. Reported per count:
end to end (from the start of `run_sweep` to the last record, worker start-up included) and steady
state (between the first and the last finished episode, i.e. without start-up). Targets from the
issue: >= 1.8x on 2 workers, >= 5,000 oracle episodes/hour on 2 cores. The machine may be shared:
the load average is printed beside the figures. Prints figures; asserts nothing.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

import sim2d3d  # noqa: F401  (selects the GL backend before mujoco is imported)
from sim2d3d.sweep import run_sweep
from sim2d3d.sweep.store import iter_records


def measure(args: list[str], workers: int) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as out:
        t0 = time.monotonic()
        res = run_sweep(args + [f"workers={workers}", f"out={out}", "progress=false", "plots=false", "sample_images=0"],
                        log=lambda m: None)
        wall = time.monotonic() - t0
        recs = list(iter_records(f"{out}/episodes.jsonl"))  # EpisodeResult records
    done = sorted(r.run["since_start_s"] for r in recs)
    n = len(recs)
    steady = (n - 1) / (done[-1] - done[0]) * 3600 if n > 1 and done[-1] > done[0] else float("nan")
    mean_ep = sum(r.timings_s.get("total", 0.0) for r in recs) / max(n, 1)
    cpu = sum(r.run.get("cpu_s", 0.0) for r in recs) / max(n, 1)
    return {"cpu_s": cpu, "workers": res.workers, "n": n, "wall_s": wall, "e2e_per_h": n / wall * 3600, "steady_per_h": steady,
            "success": sum(bool(r.success) for r in recs) / max(n, 1), "episode_s": mean_ep}


def parse(argv: list[str]) -> tuple[list[int], list[str]]:
    """(worker counts, the sweep's arguments) of a command line, checked as the sweep checks them; nothing runs."""
    from sim2d3d.config import ConfigError
    from sim2d3d.sweep.config import make_plan

    counts, args = [1, 2], []
    for a in argv:
        if a.startswith("workers="):
            text = a.split("=", 1)[1]
            if not all(x.strip().isdigit() and int(x) >= 1 for x in text.split(",")):
                raise ConfigError(f"workers: expected worker counts >= 1 like 1,2, got {text!r}")
            counts = [int(x) for x in text.split(",")]
        else:
            args.append(a)
    if not any(a.startswith("seeds=") for a in args):
        args.append("seeds=0:40")
    if not any(a.startswith("scenes=") for a in args):
        args.append("scenes=[wipe_table]")
    make_plan(args)
    return counts, args


def main(argv: list[str]) -> int:
    from sim2d3d.config import ConfigError

    try:
        counts, args = parse(argv)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    cpus = len(os.sched_getaffinity(0))
    print(f"oracle sweep benchmark: {' '.join(args)}; {cpus} CPUs, load average {os.getloadavg()[0]:.2f} at start")
    results = []
    for w in counts:
        r = measure(args, w)
        results.append(r)
        print(f"  workers={r['workers']}: {r['n']} episodes in {r['wall_s']:.1f} s -> {r['e2e_per_h']:,.0f} ep/h end to end, "
              f"{r['steady_per_h']:,.0f} ep/h steady state (mean episode {r['episode_s']:.2f} s in-worker, "
              f"{r['cpu_s']:.2f} CPU s, success {100 * r['success']:.0f}%, load avg {os.getloadavg()[0]:.2f})")
    if len(results) >= 2 and results[0]["workers"] == 1:
        for r in results[1:]:
            print(f"  scaling 1 -> {r['workers']} workers: {r['e2e_per_h'] / results[0]['e2e_per_h']:.2f}x end to end, "
                  f"{r['steady_per_h'] / results[0]['steady_per_h']:.2f}x steady state")
    cpu = sum(r["cpu_s"] for r in results) / len(results)
    print(f"  CPU-bound ceiling: {cpu:.2f} CPU s per episode -> {3600 / cpu:,.0f} ep/h per free core, "
          f"{2 * 3600 / cpu:,.0f} ep/h on 2 free cores (what the figures above reach on an unshared machine)")
    two = [r for r in results if r["workers"] == 2]
    if two:
        print(f"  target >= 5,000 ep/h on 2 workers: {'met' if two[0]['e2e_per_h'] >= 5000 else 'NOT met'} "
              f"({two[0]['e2e_per_h']:,.0f} end to end); target scaling >= 1.8x")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
