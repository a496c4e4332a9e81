"""`python -m sim2d3d.scenes`: list the registered scenes; `sheet=PATH` writes a contact sheet.

    python -m sim2d3d.scenes                          # name, skill, horizon, distractors, rounds, an instruction
    python -m sim2d3d.scenes sheet=scenes.png seeds=4 # one prompt image per scene, seeds side by side
    python -m sim2d3d.scenes sheet=bare.png scene.n_distractors=0   # scene fields, as in `run`
    python -m sim2d3d.scenes sheet=front.png camera=front robot.look=plain   # a named camera, the plain Panda
    python -m sim2d3d.scenes sheet=flat.png style=flat shadows=false  # the look (render.style / .shadows; default studio, true)
    python -m sim2d3d.scenes "scenes=[put_in_bowl,put_mug_left_of_bowl]" sheet=two.png   # some scenes (default all)
"""

from __future__ import annotations

import sys

import numpy as np


def make_tasks(scenes=None, overrides=()) -> list:
    """The tasks of `scenes` (default: all), each with the `scene.<field>=value` overrides (checked per scene)."""
    from sim2d3d.config import load_config, task_config
    from sim2d3d.tasks.registry import make_task, scene_names

    return [make_task(n, task_config(load_config([f"scene={n}", *overrides]))) for n in scenes or scene_names()]


def describe(overrides=(), scenes=None) -> list[dict]:
    """One row per scene of `scenes` (default: all): name, skill, horizon, distractor count, rounds needed
    (and `rounds=auto`'s budget: a sequence task's spare rounds shown as "2+1") and the seed-0 instruction."""
    rows = []
    for task in make_tasks(scenes, overrides):
        ep = task.build(0)
        rows.append({"scene": task.name, "skill": task.skill, "horizon_s": task.horizon_s,
                     "n_distractors": task.config.n_distractors, "min_rounds": task.min_rounds,
                     "round_budget": task.round_budget(task.config),
                     "instruction": ep.instruction})
    return rows


MAX_SEEDS = 32
"""Most seeds (columns) a contact sheet shows."""


def contact_sheet(path: str, seeds: int = 4, thumb_w: int = 320, scenes=None, overrides=(), *,
                  camera: str | None = None, look: str = "auto", style: str = "studio",
                  shadows: bool = True) -> np.ndarray:
    """Writes a grid of prompt images (rows: scenes, columns: seeds) with captions; returns it.
    camera: a named view (None: each scene's own); look: how the robot is drawn (`robot.look`);
    style, shadows: as `render.style` / `render.shadows` of a run (the same defaults)."""
    import cv2

    from sim2d3d.render import SceneRenderer
    from sim2d3d.report.overlay import write_png

    thumb_h = thumb_w * 3 // 4
    rows = []
    for task in make_tasks(scenes, overrides):
        name = task.name
        tiles = []
        for seed in range(seeds):
            ep = task.build(seed, robot_look=look, camera=camera, style=style)
            with SceneRenderer(ep.model, width=640, height=480, shadows=shadows) as r:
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


KEYS = ("sheet", "seeds", "camera", "robot.look", "style", "shadows", "scenes")


def parse(argv: list[str]) -> tuple[dict, list[str]]:
    """({sheet, seeds, camera, robot.look, style, shadows, scenes}, the scene.<field> overrides) of a command line, checked against every scene,
    nothing rendered; a ConfigError says in one line what is wrong (`main` runs what it returns)."""
    from sim2d3d.config import SCENE_PREFIX, ConfigError, load_config
    from sim2d3d.config.keys import check_keys
    from sim2d3d.tasks.registry import scene_names

    argv = [a for a in argv if a not in ("-h", "--help")]
    bad = [a for a in argv if "=" not in a]
    if bad:
        raise ConfigError(f"arguments are key=value, got {bad[0]!r} (python -m sim2d3d.scenes --help)")
    overrides = [a for a in argv if a.startswith(SCENE_PREFIX)]
    args = dict(a.split("=", 1) for a in argv if not a.startswith(SCENE_PREFIX))
    check_keys(args, KEYS, "scenes", f"valid: sheet=PATH, seeds=N, camera=NAME, robot.look=LOOK, style=STYLE, "
               f"shadows=BOOL, scenes=all|[A,B], {SCENE_PREFIX}<field>=V")
    from sim2d3d.config.selection import parse_scenes

    chosen = parse_scenes(args.get("scenes"))
    seeds = args.get("seeds", "4")
    if not (seeds.isascii() and seeds.isdigit() and 1 <= int(seeds) <= MAX_SEEDS):
        raise ConfigError(f"seeds: expected an integer in [1, {MAX_SEEDS}] (columns of the contact sheet), got {seeds[:40]!r}")
    from sim2d3d.config.sections import RENDER_STYLES, RenderConfig

    style = args.get("style", RenderConfig.style)
    if style not in RENDER_STYLES:
        raise ConfigError(f"style: expected one of {', '.join(RENDER_STYLES)}, got {style[:40]!r}")
    shadows = args.get("shadows", str(RenderConfig.shadows)).lower()
    if shadows not in ("true", "false"):
        raise ConfigError(f"shadows: expected true or false, got {shadows[:40]!r}")
    if "sheet" in args and not args["sheet"].strip():
        raise ConfigError("sheet= is empty; give a PNG path")
    from sim2d3d.camera import camera_view
    from sim2d3d.robot.look import check_look

    picked = {}
    for key, check, default in (("camera", lambda v: camera_view(v).name if v else None, ""),
                                ("robot.look", check_look, "auto")):
        try:
            picked[key] = check(args.get(key, default))
        except ValueError as e:
            raise ConfigError(f"{key}: {e}") from None
    for name in scene_names():
        load_config([f"scene={name}", *overrides], tool="scenes")
    return {**args, "seeds": int(seeds), "style": style, "shadows": shadows == "true", "scenes": chosen,
            **picked}, overrides


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__)
        return 0
    from sim2d3d.config import ConfigError

    try:
        args, overrides = parse(argv)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    try:
        rows = describe(overrides, args["scenes"])
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    width = max(len(r["scene"]) for r in rows)
    for r in rows:
        spare = r["round_budget"] - r["min_rounds"]
        rounds = f"{r['min_rounds']}+{spare}" if spare else str(r["min_rounds"])
        print(f"{r['scene']:<{width}}  skill={r['skill']:<10} horizon={r['horizon_s']:.0f}s  "
              f"distractors={r['n_distractors']}  rounds={rounds}  {r['instruction']!r}")
    if "sheet" in args:
        contact_sheet(args["sheet"], seeds=args["seeds"], scenes=args["scenes"], overrides=overrides, camera=args["camera"],
                      look=args["robot.look"], style=args["style"], shadows=args["shadows"])
        print(f"contact sheet: {args['sheet']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
