"""`python -m sim2d3d.perturb`: every perturbation axis, when it acts and what each level means in units.

    python -m sim2d3d.perturb                    # a text table of the implemented axes
    python -m sim2d3d.perturb format=markdown    # the same as a markdown table (docs/perturbations.md holds it)
    python -m sim2d3d.perturb axis=camera        # one axis
    python -m sim2d3d.perturb sheet=perturb.png scene=put_in_bowl seed=3 level=3   # a picture of every axis

An episode takes `perturb.<axis>=LEVEL` (0 = none, 1-3; `perturb.split=out` draws the held-out banks);
a sweep takes `perturb=suite` (every axis at every level against level 0 on the same seeds).
"""

from __future__ import annotations

import sys
from typing import NamedTuple

KEYS = ("format", "axis", "sheet", "scene", "seed", "level")
FORMATS = ("text", "markdown")


class PerturbArgs(NamedTuple):
    """A checked command line: the table's format and the axes it lists, or the sheet to draw of them
    (its path; None: the table) with its scene, seed and level."""

    format: str
    axes: tuple[str, ...]
    sheet: str | None = None
    scene: str = "put_in_bowl"
    seed: int = 0
    level: int = 3


def parse(argv: list[str]) -> PerturbArgs:
    """The command line, checked; a ConfigError (one line) says what is wrong."""
    from sim2d3d.config import ConfigError
    from sim2d3d.config.keys import key_values
    from sim2d3d.perturb.registry import implemented
    from sim2d3d.results.fields import printable

    args = key_values(argv, KEYS, "perturb")
    fmt = args.get("format", "text")
    if fmt not in FORMATS:
        raise ConfigError(f"format: expected one of {', '.join(FORMATS)}, got {printable(fmt)!r}")
    axes = implemented()
    if "axis" in args:
        if args["axis"] not in axes:
            raise ConfigError(f"axis: {printable(args['axis'])!r} is not one of {', '.join(axes)}")
        axes = (args["axis"],)
    sheet = args.get("sheet")
    if sheet is not None and not sheet.strip():
        raise ConfigError("sheet= needs the path of the PNG to write")
    if sheet is None and any(k in args for k in ("scene", "seed", "level")):
        raise ConfigError("scene=, seed= and level= are for sheet=PATH")
    from sim2d3d.config.selection import parse_scenes
    from sim2d3d.perturb.levels import MAX_LEVEL

    scene = args.get("scene", "put_in_bowl")
    if len(parse_scenes(scene)) != 1:
        raise ConfigError(f"scene: one scene name, got {printable(scene)!r}")
    seed, level = args.get("seed", "0"), args.get("level", "3")
    if not seed.isdigit():
        raise ConfigError(f"seed: expected an integer >= 0, got {printable(seed)!r}")
    if not (level.isdigit() and 1 <= int(level) <= MAX_LEVEL):
        raise ConfigError(f"level: expected an integer in 1..{MAX_LEVEL}, got {printable(level)!r}")
    return PerturbArgs(fmt, axes, sheet, scene, int(seed), int(level))


def table(args: PerturbArgs) -> str:
    """The axes' table: axis, stage, levels 1-3, what `perturb.split=out` changes."""
    from sim2d3d.perturb.registry import get_axis

    rows = []
    for name in args.axes:
        ax = get_axis(name)
        rows.append((f"`{name}`" if args.format == "markdown" else name, ax.stage,
                     *(ax.levels[k] for k in (1, 2, 3)), ax.heldout or "-"))
    head = ("axis", "stage", "level 1", "level 2", "level 3", "perturb.split=out")
    if args.format == "markdown":
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows]) + "\n"
    out = []
    for r in rows:
        out.append(f"{r[0]} ({r[1]})")
        out += [f"  {h}: {v}" for h, v in zip(head[2:], r[2:])]
    return "\n".join(out) + "\n"


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        return 0
    from sim2d3d.config import ConfigError

    try:
        args = parse(argv)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.sheet is None:
        sys.stdout.write(table(args))
        return 0
    from sim2d3d.perturb.sheet import perturbation_sheet

    img = perturbation_sheet(args.sheet, args.scene, args.seed, args.level, args.axes)
    print(f"wrote {args.sheet} ({img.shape[1]} x {img.shape[0]} px: {args.scene} seed {args.seed}, unperturbed and "
          f"{len(args.axes)} axes at level {args.level})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
