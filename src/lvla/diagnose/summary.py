"""Statistics, JSON output and progress bars shared by the diagnostics."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from lvla.artifacts import write_json


def stats(values: Iterable[float], digits: int = 4) -> dict:
    """mean, median, p10, p90, min, max and n of a sample (NaNs dropped); ``{"n": 0}`` when empty."""
    v = np.asarray(list(values) if not isinstance(values, np.ndarray) else values, dtype=float).ravel()
    v = v[np.isfinite(v)]
    if not len(v):
        return {"n": 0}
    q = np.percentile(v, [10, 50, 90])
    out = {"mean": v.mean(), "median": q[1], "p10": q[0], "p90": q[2], "min": v.min(), "max": v.max()}
    return {k: round(float(x), digits) for k, x in out.items()} | {"n": int(len(v))}


def pct(flags: Iterable[bool]) -> float | None:
    """Percentage of true flags (2 decimals); None for an empty sample."""
    f = np.asarray(list(flags), dtype=float)
    return round(100.0 * float(f.mean()), 2) if len(f) else None


def plain(value: Any) -> Any:
    """``value`` with numpy scalars and arrays turned into Python numbers and lists (JSON-ready)."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def write(result: Any, out: Path | None, name: str) -> Path | None:
    """``<out>/<name>.json`` (atomic, sorted keys); nothing without an output folder."""
    return write_json(plain(result), Path(out) / f"{name}.json") if out is not None else None


def progress(items: Iterable, desc: str, total: int | None = None) -> Iterable:
    """A tqdm bar on stderr over ``items``, off with ``LVLA_PROGRESS=0``."""
    from tqdm import tqdm

    return tqdm(items, desc=desc, total=total, file=sys.stderr, disable=os.environ.get("LVLA_PROGRESS") == "0")
