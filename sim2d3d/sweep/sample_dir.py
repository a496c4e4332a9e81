"""The folder of a sampled episode's files (``episodes/<key_dir(key)>/prompt.png``, ...): readable,
deterministic and unique per episode key, whatever characters its swept values hold.

``key_dir`` is the key with every character outside ``[A-Za-z0-9_.=+-]`` as ``_`` (``/`` as ``__``),
cut to `READABLE_CHARS`, then ``-`` and the first 12 hex digits of the SHA-256 of the exact key: two
keys that differ only in punctuation (``preset=a b`` and ``preset=a_b``) get two folders. Sweeps
written before it used the readable part alone (`legacy_key_dir`); the report still finds those
where that name is one episode's only.
"""

from __future__ import annotations

import hashlib
import re

READABLE_CHARS = 96  # of the sanitized key kept in the name (a file name holds at most 255 bytes)
HASH_CHARS = 12


def legacy_key_dir(key: str) -> str:
    """The folder name sweeps used before `key_dir` (not unique: ``a b`` and ``a_b`` collide)."""
    return re.sub(r"[^A-Za-z0-9_.=+-]", "_", key.replace("/", "__"))


def key_dir(key: str) -> str:
    """A unique, deterministic folder name for an episode key (sample images)."""
    digest = hashlib.sha256(key.encode("utf-8", "surrogatepass")).hexdigest()[:HASH_CHARS]
    return f"{legacy_key_dir(key)[:READABLE_CHARS]}-{digest}"
