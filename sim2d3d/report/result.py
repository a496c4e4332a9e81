"""Writes an episode's files: result.json, prompt.png, overlay.png and optionally episode.mp4."""

from __future__ import annotations

import json
import os
from pathlib import Path

from sim2d3d.report.overlay import before_after, write_png
from sim2d3d.results import EpisodeResult


def write_json_atomic(path: Path, record: EpisodeResult) -> None:
    """Writes a record as strict JSON via a temporary file and rename, so a reader never sees half a
    file; non-finite numbers become null (see sim2d3d.results)."""
    data = record.to_dict()
    tmp = path.with_suffix(path.suffix + ".tmp")
    with open(tmp, "w") as f:
        json.dump(data, f, indent=2, sort_keys=False, allow_nan=False)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def write_episode(out_dir: str | Path, output) -> dict[str, Path]:
    """Writes the files of one EpisodeOutput into `out_dir`; returns their paths by name."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = {"prompt": out / "prompt.png", "overlay": out / "overlay.png", "result": out / "result.json"}
    write_png(paths["prompt"], output.prompt_rgb)
    r = output.result
    if output.final_rgb is None:
        raise ValueError("this episode ran with pictures=False: it has no final frame to draw")
    title = f"{r.instruction} | success={r.success} progress={r.progress:.2f} failure={r.failure.value}"
    overlay = output.overlay._asdict()
    write_png(paths["overlay"], before_after(output.prompt_rgb, output.final_rgb, title=title, **overlay))
    if output.video is not None and output.video.frames:
        paths["video"] = output.video.write(out / "episode.mp4")
    write_json_atomic(paths["result"], r)
    return paths
