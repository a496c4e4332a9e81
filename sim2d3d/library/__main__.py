"""`python -m sim2d3d.library`: list the object library; `sheet=PATH` writes its contact sheet.

    python -m sim2d3d.library                       # name, category, base, nouns of every object
    python -m sim2d3d.library sheet=objects.png     # one picture per object (tile=256 cols=6)
"""

from __future__ import annotations

import sys
from typing import NamedTuple

KEYS = ("sheet", "tile", "cols")


class LibraryArgs(NamedTuple):
    """A checked command line: the contact sheet's path (None: list only), tile size [px], columns."""

    sheet: str | None
    tile: int
    cols: int


def parse(argv: list[str]) -> LibraryArgs:
    """The command line, checked, nothing read or written; ConfigError (one line) says what is wrong."""
    from sim2d3d.config import ConfigError
    from sim2d3d.config.keys import key_values

    args = key_values(argv, KEYS, "library")
    if "sheet" in args and not args["sheet"]:
        raise ConfigError("sheet= needs the path of the PNG to write")
    try:
        tile, cols = int(args.get("tile", 256)), int(args.get("cols", 6))
    except ValueError:
        raise ConfigError("tile= and cols= expect integers") from None
    if not (32 <= tile <= 1024 and 1 <= cols <= 32):
        raise ConfigError(f"tile must be in [32, 1024] px and cols in [1, 32], got {tile}, {cols}")
    return LibraryArgs(args.get("sheet"), tile, cols)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        return 0
    from sim2d3d.config import ConfigError
    from sim2d3d.results.fields import printable

    try:
        args = parse(argv)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    tile, cols = args.tile, args.cols
    from sim2d3d.library import catalog
    from sim2d3d.library.schema import ObjectFileError

    try:
        rows = [(catalog.load(n)) for n in catalog.names()]
    except ObjectFileError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    width, cat = max(len(d.name) for d in rows), max(len(d.category) for d in rows)
    for d in rows:
        print(f"{d.name:<{width}}  {d.category:<{cat}}  {d.base:<5}  {', '.join(d.nouns)}  ({', '.join(d.adjectives)})")
    if args.sheet is not None:
        from sim2d3d.library.sheet import render_sheet

        try:
            render_sheet(args.sheet, tile=tile, cols=cols)
        except (OSError, ValueError) as e:
            print(f"error: cannot write {printable(args.sheet)}: {printable(str(e))}", file=sys.stderr)
            return 2
        print(f"contact sheet: {args.sheet}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
