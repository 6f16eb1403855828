"""The 90 structural templates and the parameter sampler."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lvla.stl.syntax import Always, And, Eventually, Or, Predicate, horizon, walk
from lvla.stl.templates import (
    N_SELF_MIRROR_STRUCTURES,
    STRUCTURES,
    SamplerRanges,
    held_out_structures,
    sample_formula,
)

RANGES = SamplerRanges(("x", "y", "z"), {"x": (0.5, 9.5), "y": (0.5, 7.5), "z": (0.2, 3.0)}, 200, 5, 2)


def test_ninety_distinct_structures():
    assert len(STRUCTURES) == 90
    assert len({s.name for s in STRUCTURES}) == 90
    assert [s.id for s in STRUCTURES] == list(range(90))
    assert sum(s.junction is None for s in STRUCTURES) == 18
    assert N_SELF_MIRROR_STRUCTURES == 30
    assert STRUCTURES[0].name == "F(p)" and STRUCTURES[17].name == "GFG(p|p)"
    assert STRUCTURES[18].name == "F(p)&F(p)" and STRUCTURES[89].name == "GFG(p)|GFG(p)"


def _shape(f):
    """The operator skeleton of a tree, parameters erased."""
    if isinstance(f, Predicate):
        return "p"
    if isinstance(f, Eventually | Always):
        return f"{'F' if isinstance(f, Eventually) else 'G'}({_shape(f.child)})"
    return f"({_shape(f.left)}{'&' if isinstance(f, And) else '|'}{_shape(f.right)})"


def _expected_shape(structure):
    def term(word, atom):
        for op in reversed(word):
            atom = f"{op}({atom})"
        return atom

    if structure.junction is None:
        atom = {"pred": "p", "and": "(p&p)", "or": "(p|p)"}[structure.atom]
        return term(structure.words[0], atom)
    sym = "&" if structure.junction == "and" else "|"
    return f"({term(structure.words[0], 'p')}{sym}{term(structure.words[1], 'p')})"


@pytest.mark.parametrize("structure", STRUCTURES, ids=lambda s: s.name)
def test_sampled_formula_has_its_structure(structure):
    f = sample_formula(structure, RANGES, np.random.default_rng(structure.id))
    assert _shape(f) == _expected_shape(structure)


@settings(max_examples=200)
@given(st.sampled_from(STRUCTURES), st.integers(0, 2**32 - 1), st.integers(3, 300), st.integers(1, 8))
def test_sampler_respects_ranges(structure, seed, max_horizon, min_window):
    if 3 * (min_window - 1) > max_horizon:
        return
    ranges = SamplerRanges(RANGES.signals, RANGES.thresholds, max_horizon, min_window, 2)
    f = sample_formula(structure, ranges, np.random.default_rng(seed))
    assert horizon(f) <= max_horizon
    for node in walk(f):
        if isinstance(node, Eventually | Always):
            assert node.b - node.a + 1 >= min_window
        if isinstance(node, Predicate):
            lo, hi = RANGES.thresholds[node.signal]
            assert lo <= node.threshold <= hi and round(node.threshold, 2) == node.threshold


def test_box_atoms_use_two_signals():
    for s in STRUCTURES:
        if s.atom in ("and", "or"):
            f = sample_formula(s, RANGES, np.random.default_rng(s.id))
            inner = [n for n in walk(f) if isinstance(n, And | Or)][0]
            assert inner.left.signal != inner.right.signal


def test_held_out_structures_are_self_mirror_and_seeded():
    a = held_out_structures(3, np.random.default_rng(5))
    assert a == held_out_structures(3, np.random.default_rng(5)) and len(set(a)) == 3
    assert all(STRUCTURES[i].self_mirror for i in held_out_structures(30, np.random.default_rng(0)))
    with pytest.raises(ValueError, match=r"\[0, 30\]"):
        held_out_structures(31, np.random.default_rng(0))
