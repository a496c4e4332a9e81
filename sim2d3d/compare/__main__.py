"""`python -m sim2d3d.compare DIR_A DIR_B [DIR_C ...] out=DIR [bootstrap=2000] [bootstrap_seed=0] [names=[a,b]] [retest=auto] [plots=true]`

Compares sweep folders (made by `python -m sim2d3d.sweep`) on the episodes they share, paired by
(scene, seed, swept setting): per scene and overall each run's success with its Wilson 95%
interval, each pair's success difference with a paired-bootstrap 95% interval and an exact McNemar
p-value, the open-loop metric differences, and a one-line verdict; with three or more runs, how
the ranking by each open-loop metric agrees with the ranking by success (Spearman's rho, MMRV).
Unpaired and duplicate episodes are listed; different versions or configs (beyond the policy) are
flagged.

  out=DIR          where compare.md, compare.csv, compare_runs.json, compare_success.png,
                   compare_diffs.png go (default outputs/compare; a folder, made when missing)
  bootstrap=N      paired-bootstrap resamples, 1 to 100000 (default 2000)
  bootstrap_seed=N bootstrap seed, a non-negative integer (default 0): the same data and seed give
                   the same intervals (`seed=` is not a key here: episodes' seeds are the runs' own)
  names=[a,b,...]  run names (default: the folder names)
  retest=auto|true|false   test-retest section (auto: on when the configs are the same, policy
                   included, `policy.sample_seed` aside)
  plots=true|false

Lines of a run's episodes.jsonl that are not records (a field of the wrong type, cut short) are left
out and flagged, one flag per distinct problem (`file:line: field 'success' must be a bool ...`).

Exit status: 0 written, 2 bad arguments, an unusable out= or unusable run folders, 1 a file that
could not be written (one line on stderr).
"""

from __future__ import annotations

import os
import sys

from sim2d3d.config.keys import nearest
from sim2d3d.report.files import check_out, safe_text
from sim2d3d.results.fields import printable

KEYS = ("out", "bootstrap", "bootstrap_seed", "names", "retest", "plots")
HINTS = {"seed": "seed= is not a compare key: the bootstrap's seed is bootstrap_seed= (the episodes' seeds are "
                 "those of the runs)"}
RETEST = ("auto", "true", "false")
BOOLS = {"true": True, "false": False, "1": True, "0": False, "yes": True, "no": False}


class ArgError(ValueError):
    pass


def _int(key: str, value: str) -> int:
    try:
        return int(value)
    except ValueError:
        raise ArgError(f"{key}= expects an integer, got {printable(value)!r}") from None


def _names(value: str) -> list[str]:
    inner = value.strip()
    if inner.startswith("[") and inner.endswith("]"):
        inner = inner[1:-1]
    return [n.strip() for n in inner.split(",") if n.strip()]


def parse_args(argv: list[str]) -> tuple[list[str], dict]:
    """Run folders (positional) and the options (key=value); `ArgError` names what is wrong."""
    dirs, opts = [], {"out": "outputs/compare", "n_boot": 2000, "bootstrap_seed": 0, "names": None,
                      "retest": "auto", "plots": True}
    given = set()
    for a in argv:
        if "=" not in a or os.path.isdir(a):
            dirs.append(a)
            continue
        key, value = a.split("=", 1)
        if key in HINTS:
            raise ArgError(HINTS[key])
        if key not in KEYS:
            guess = nearest(key, KEYS)
            mean = f"; did you mean {' or '.join(g + '=' for g in guess)}?" if guess else ""
            raise ArgError(f"{printable(key)}: not a key of python -m sim2d3d.compare{mean} (keys: {', '.join(KEYS)}; "
                           "run folders are given without key=)")
        if key in given:
            raise ArgError(f"{key}: given twice to python -m sim2d3d.compare; give each key once")
        given.add(key)
        if key == "bootstrap":
            opts["n_boot"] = _int(key, value)
        elif key == "bootstrap_seed":
            opts["bootstrap_seed"] = _int(key, value)
            if opts["bootstrap_seed"] < 0:
                raise ArgError(f"bootstrap_seed= expects a non-negative integer, got {printable(value)!r}")
        elif key == "names":
            opts["names"] = _names(value)
        elif key == "plots":
            if value.lower() not in BOOLS:
                raise ArgError(f"plots= expects true or false, got {printable(value)!r}")
            opts["plots"] = BOOLS[value.lower()]
        elif key == "retest" and value not in RETEST:
            raise ArgError(f"retest= expects one of {', '.join(RETEST)}, got {printable(value)!r}")
        else:
            opts[key] = value
    check_out(opts["out"])
    return dirs, opts


def parse(argv: list[str]) -> tuple[list[str], dict]:
    """The command line checked, nothing read or written (what `main` runs); ArgError says what is wrong."""
    return parse_args([a for a in argv if a not in ("-h", "--help")])


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        return 0 if argv else 2
    from sim2d3d.compare.load import LoadError
    from sim2d3d.compare.write import run_compare
    from sim2d3d.report.files import OutError

    try:
        dirs, opts = parse(argv)
        written = run_compare(dirs, **opts)
    except (ArgError, LoadError, OutError) as e:
        print(f"error: {printable(str(e), 2000)}", file=sys.stderr)
        return 2
    except OSError as e:
        where = printable(str(e.filename)) if e.filename else "the out= folder"
        print(f"error: cannot write {where}: {e.strerror or e}", file=sys.stderr)
        return 1
    for line in (r.verdict() for r in written.comparison.pairs):
        print(safe_text(line))
    for f in written.flags:
        print(safe_text(f"flag ({f.kind}): {f.text}"))
    print(f"see {printable(str(written.files['compare_md']))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
