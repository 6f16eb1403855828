"""Flat dotted keys of nested mappings."""

from __future__ import annotations

from lvla.mappings import flatten


def test_flatten_keeps_leaves_and_empty_mappings() -> None:
    assert flatten({"a": {"b": {"c": 1}}, "e": {}, "f": [1]}) == {"a.b.c": 1, "e": {}, "f": [1]}
    assert flatten({"x": 1}, "p.") == {"p.x": 1}
