"""Turn anything a record holds into strict JSON values: serialising a record never fails.

NaN and +-inf become ``null`` and their paths are reported, numpy scalars and arrays become
Python numbers and lists, tuples become lists, enums their values; rounding never overflows
(``1e308`` stays ``1e308``).
"""

from __future__ import annotations

import math
from enum import Enum
from typing import Any

import numpy as np


def round_finite(x: float, digits: int) -> float:
    """`round(x, digits)` for finite x, exact where rounding would overflow (|x| huge)."""
    if not math.isfinite(x) or abs(x) >= 1e15:
        return x
    return round(x, digits)


def utf8_text(text: str) -> str:
    """`text` as UTF-8 can hold it (a parquet column, a CSV cell): surrogate pairs joined, a lone
    surrogate (a cut ``\\ud83d`` escape in an answer, a non-UTF-8 byte of a command line) as U+FFFD."""
    try:
        text.encode("utf-8")
        return text
    except UnicodeEncodeError:
        return text.encode("utf-16-le", "surrogatepass").decode("utf-16-le", "replace")


def json_safe(obj: Any, path: str = "", non_finite: list[str] | None = None) -> Any:
    """`obj` as plain JSON values; the paths of non-finite numbers (now null) go to `non_finite`."""
    if isinstance(obj, Enum):
        return obj.value
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, (int, np.integer)) and not isinstance(obj, np.bool_):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        if math.isfinite(x):
            return x
        if non_finite is not None:
            non_finite.append(path or "$")
        return None
    if isinstance(obj, np.ndarray):
        return json_safe(obj.tolist(), path, non_finite)
    if isinstance(obj, dict):
        return {str(k): json_safe(v, f"{path}.{k}" if path else str(k), non_finite) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v, f"{path}[{i}]", non_finite) for i, v in enumerate(obj)]
    return str(obj)
