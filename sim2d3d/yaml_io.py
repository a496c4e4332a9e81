"""YAML read with libyaml's C parser where PyYAML has it (the pure-Python one was ~0.8 s of every
process's start: the library's 37 object files and the declared tasks are read by each worker)."""

from __future__ import annotations

import yaml

SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
"""PyYAML's safe loader, on the C parser when available (the same documents, the same values)."""


def safe_load(text: str):
    """`yaml.safe_load(text)` on `SafeLoader`."""
    return yaml.load(text, Loader=SafeLoader)
