"""Response cache on disk: (adapter, model id, preset, prompt text, image, generation settings) -> answer.

One small JSON file per key (``<dir>/<k[:2]>/<k>.json``, written via a temporary file and a rename),
so parallel runs may share a folder. Only answer texts are stored, never errors or secrets.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from pathlib import Path

from sim2d3d.prompts import Prompt, image_hash

MODES = ("auto", "on", "off")


def default_cache_dir() -> Path:
    env = os.environ.get("SIM2D3D_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "sim2d3d" / "responses"


def cache_key(adapter: str, model_id: str, prompt: Prompt, generation: dict) -> str:
    """sha256 over everything that decides the answer (the prompt text includes the generation suffix)."""
    blob = json.dumps({
        "adapter": adapter,
        "model": model_id,
        "preset": prompt.preset,
        "asks": prompt.asks,
        "text": prompt.text_hash(),
        "image": image_hash(prompt.image),
        "generation": generation,
    }, sort_keys=True)
    return hashlib.sha256(blob.encode("utf-8")).hexdigest()


class ResponseCache:
    """Answer texts by key in a folder."""

    def __init__(self, root: str | Path):
        self.root = Path(root).expanduser()

    def _path(self, key: str) -> Path:
        return self.root / key[:2] / f"{key}.json"

    def get(self, key: str) -> str | None:
        try:
            rec = json.loads(self._path(key).read_text())
        except (OSError, ValueError):
            return None
        ans = rec.get("answer") if isinstance(rec, dict) else None
        return ans if isinstance(ans, str) else None

    def put(self, key: str, answer: str, meta: dict | None = None) -> None:
        path = self._path(key)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.{time.monotonic_ns()}.tmp")
        tmp.write_text(json.dumps({"answer": answer, "meta": meta or {}, "created": time.time()}))
        os.replace(tmp, path)

    def __len__(self) -> int:
        return sum(1 for _ in self.root.glob("*/*.json")) if self.root.is_dir() else 0
