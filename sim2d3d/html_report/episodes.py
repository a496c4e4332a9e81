"""The gallery's data: one JSON-ready dict per episode, its pictures copied next to the report and
downscaled (OpenCV) into thumbnails, so a sweep of thousands of episodes loads small images only.
Copies and thumbnails are written whole or not at all (a temporary file, then a rename); a file
that is a link to outside its run folder is not copied (see `data.episode_files`)."""

from __future__ import annotations

import math
import os
from pathlib import Path

import cv2

from sim2d3d.html_report.data import PICTURES, VIDEO, RunData, episode_files
from sim2d3d.report.files import copy_file
from sim2d3d.report.image_file import read_image, write_image
from sim2d3d.results import EpisodeResult
from sim2d3d.results.read import identity
from sim2d3d.sweep.sample_dir import key_dir

THUMB_WIDTH_PX = 240
ANSWER_CHARS = 4000  # an answer longer than this is cut in the page (the record keeps it whole)


def thumbnail(src: Path, dst: Path, width_px: int = THUMB_WIDTH_PX) -> bool:
    """A JPEG of `src` at most `width_px` wide (INTER_AREA); False when `src` is not an image."""
    img = read_image(src)
    if img is None:
        return False
    h, w = img.shape[:2]
    if w > width_px:
        img = cv2.resize(img, (width_px, max(1, round(h * width_px / w))), interpolation=cv2.INTER_AREA)
    dst.parent.mkdir(parents=True, exist_ok=True)
    tmp = dst.with_name(f".{dst.stem}.{os.getpid()}.tmp.jpg")  # the extension tells OpenCV the format
    try:
        ok = write_image(tmp, img, [cv2.IMWRITE_JPEG_QUALITY, 82])
        if ok:
            os.replace(tmp, dst)
        return ok
    finally:
        tmp.unlink(missing_ok=True)


def _answers(record: EpisodeResult) -> list:
    out = []
    for a in record.answers:
        if isinstance(a, str) and len(a) > ANSWER_CHARS:
            a = a[:ANSWER_CHARS] + f"\n... [cut: {len(a)} characters in the record]"
        out.append(a)
    return out


def _media(run_dir: str, record: EpisodeResult, files: dict[str, Path], out: Path) -> dict:
    """Copies the episode's files under out/files/, thumbnails under out/thumbs/; their relative paths."""
    rel = f"{run_dir}/{key_dir(identity(record))}"
    media: dict = {}
    for name, src in files.items():
        full = f"files/{rel}/{name}"
        (out / full).parent.mkdir(parents=True, exist_ok=True)
        copy_file(src, out / full)
        if name == VIDEO:
            media["video"] = full
        elif name in PICTURES:
            thumb = f"thumbs/{rel}/{Path(name).stem}.jpg"
            media[Path(name).stem] = {"full": full, "thumb": thumb if thumbnail(src, out / thumb) else full}
    return media


def _finite(v):
    return v if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) else None


def episode_entry(run: RunData, record: EpisodeResult) -> dict:
    """The fields a card shows (no pictures): text stays text, the page escapes it."""
    p = record.parse
    return {
        "run": run.name, "key": identity(record), "scene": record.scene,
        "seed": record.seed, "success": bool(record.success), "failure": record.failure.value,
        "detail": record.failure_detail, "instruction": record.instruction or "",
        "sweep": {k: str(record.sweep.get(k)) for k in run.swept_keys},
        "parse": p.failure if p else "", "parse_problems": list(p.failures) if p else [],
        "lift": list(record.lift_flags), "skill": list(record.skill_flags), "flags": list(record.flags),
        "metrics": {k: _finite(v) for k, v in record.metrics.items() if not k.endswith("_px")},
        "progress": _finite(record.progress), "measure": _finite(record.measure), "answers": _answers(record),
        "subgoals": dict(record.subgoals) or None,
        "executed": record.executed,
    }


def gallery(runs: list[RunData], out: Path, problems: list[str] | None = None) -> list[dict]:
    """Every episode of every run, with its media (sampled episodes) copied and thumbnailed; files
    left out (links to outside a run folder) are added to `problems`."""
    entries = []
    for i, run in enumerate(runs):
        run_dir = f"run{i}"
        for r in run.records:
            entry = episode_entry(run, r)
            entry["media"] = _media(run_dir, r, episode_files(run, r, problems), out)
            entries.append(entry)
    return entries
