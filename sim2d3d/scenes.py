"""`python -m sim2d3d.scenes`: list the registered scenes; `sheet=PATH` writes a contact sheet.

    python -m sim2d3d.scenes                          # name, skill, an example instruction
    python -m sim2d3d.scenes sheet=scenes.png seeds=4 # one prompt image per scene, seeds side by side
"""

from __future__ import annotations

import sys

import numpy as np


def describe() -> list[dict]:
    """One row per scene: name, skill, horizon and the seed-0 instruction."""
    from sim2d3d.tasks.registry import make_task, scene_names

    rows = []
    for name in scene_names():
        task = make_task(name)
        ep = task.build(0)
        rows.append({"scene": name, "skill": task.skill, "horizon_s": task.horizon_s, "instruction": ep.instruction})
    return rows


def contact_sheet(path: str, seeds: int = 4, thumb_w: int = 320, scenes=None) -> np.ndarray:
    """Writes a grid of prompt images (rows: scenes, columns: seeds) with captions; returns it."""
    import cv2

    from sim2d3d.render import SceneRenderer
    from sim2d3d.report.overlay import write_png
    from sim2d3d.tasks.registry import make_task, scene_names

    thumb_h = thumb_w * 3 // 4
    rows = []
    for name in scenes or scene_names():
        task = make_task(name)
        tiles = []
        for seed in range(seeds):
            ep = task.build(seed)
            with SceneRenderer(ep.model, width=640, height=480) as r:
                img = r.rgb(ep.data, ep.camera)
            tile = cv2.resize(img, (thumb_w, thumb_h), interpolation=cv2.INTER_AREA)
            cv2.rectangle(tile, (0, 0), (thumb_w, 34), (25, 25, 25), -1)
            cv2.putText(tile, f"{name}  seed {seed}", (6, 13), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (255, 255, 255), 1, cv2.LINE_AA)
            cv2.putText(tile, ep.instruction[:52], (6, 28), cv2.FONT_HERSHEY_SIMPLEX, 0.4, (200, 230, 255), 1, cv2.LINE_AA)
            tiles.append(tile)
        rows.append(np.concatenate(tiles, axis=1))
    sheet = np.concatenate(rows, axis=0)
    write_png(path, sheet)
    return sheet


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        return 0
    try:
        args = dict(a.split("=", 1) for a in argv)
    except ValueError:
        print(f"error: arguments are key=value, got {argv}\n{__doc__}", file=sys.stderr)
        return 2
    unknown = set(args) - {"sheet", "seeds"}
    if unknown:
        print(f"error: unknown keys {sorted(unknown)}; valid: sheet, seeds", file=sys.stderr)
        return 2
    rows = describe()
    width = max(len(r["scene"]) for r in rows)
    for r in rows:
        print(f"{r['scene']:<{width}}  skill={r['skill']:<10} horizon={r['horizon_s']:.0f}s  {r['instruction']!r}")
    if "sheet" in args:
        contact_sheet(args["sheet"], seeds=int(args.get("seeds", 4)))
        print(f"contact sheet: {args['sheet']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
