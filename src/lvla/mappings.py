"""Nested mappings: flat dotted keys (MLflow params, checkpoint config comparisons) and a canonical hash."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from typing import Any


def flatten(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": 1}}`` -> ``{"a.b": 1}``; an empty nested mapping stays as the value ``{}``."""
    flat: dict[str, Any] = {}
    for key, value in data.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping) and value:
            flat.update(flatten(value, f"{name}."))
        else:
            flat[name] = value
    return flat


def _json_default(value: Any) -> Any:
    """JSON fallback: numpy or torch values via ``tolist``/``item``, sets sorted, anything else ``str``."""
    for method in ("tolist", "item"):  # tolist first: it also turns a scalar into a plain number
        if callable(getattr(value, method, None)):
            return getattr(value, method)()
    if isinstance(value, set | frozenset):
        return sorted(value, key=str)
    return str(value)


def to_json(data: Any, **kwargs: Any) -> str:
    """JSON with sorted keys; numpy values and sets converted (:func:`_json_default`)."""
    return json.dumps(data, default=_json_default, sort_keys=True, **kwargs)


def params_hash(params: Mapping[str, Any]) -> str:
    """First 16 hex chars of the sha256 of the canonical JSON (sorted keys, compact) of ``params``."""
    canonical = to_json(params, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(canonical.encode()).hexdigest()[:16]
