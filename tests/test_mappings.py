"""Flat dotted keys of nested mappings."""

from __future__ import annotations

import json

from lvla.mappings import flatten, params_hash, to_json


def test_flatten_keeps_leaves_and_empty_mappings() -> None:
    assert flatten({"a": {"b": {"c": 1}}, "e": {}, "f": [1]}) == {"a.b.c": 1, "e": {}, "f": [1]}
    assert flatten({"x": 1}, "p.") == {"p.x": 1}


PARAMS = {"seed": 7, "formulas": {"per_structure": {"train": 12, "test": 3}, "depths": [1, 2]}, "name": "tiny"}


def test_params_hash_stable_order_independent_and_value_sensitive() -> None:
    reordered = {"name": "tiny", "formulas": {"depths": [1, 2], "per_structure": {"test": 3, "train": 12}}, "seed": 7}
    assert params_hash(PARAMS) == params_hash(reordered) == params_hash(json.loads(json.dumps(PARAMS)))
    assert len(params_hash(PARAMS)) == 16 and int(params_hash(PARAMS), 16) >= 0
    changed = {**PARAMS, "formulas": {**PARAMS["formulas"], "per_structure": {"train": 13, "test": 3}}}
    assert params_hash(changed) != params_hash(PARAMS)
    assert params_hash({"a": 1}) != params_hash({"a": "1"})
    assert params_hash({}) == "44136fa355b3678a"  # sha256("{}"): pinned so the hash never drifts silently


def test_to_json_converts_numpy_and_sets() -> None:
    import numpy as np

    assert to_json({"b": np.float32(0.5), "a": {3, 1}, "c": np.arange(2)}) == '{"a": [1, 3], "b": 0.5, "c": [0, 1]}'
