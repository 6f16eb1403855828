"""Hypothesis strategies for STL trees over the default vocabulary."""

from __future__ import annotations

from hypothesis import strategies as st

from lvla.stl.syntax import Always, And, Eventually, Implies, Not, Or, Predicate, Until

SIGNALS = ("x", "y", "z")

thresholds = st.one_of(
    st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False),
    st.integers(-300, 300).map(lambda k: k / 100),  # the bank's rounded thresholds
)
predicates = st.builds(Predicate, st.sampled_from(SIGNALS), st.sampled_from(("<=", ">=")), thresholds)


@st.composite
def bounds(draw: st.DrawFn, max_b: int = 12) -> tuple[int, int]:
    a = draw(st.integers(0, max_b))
    return a, draw(st.integers(a, max_b))


def _extend(children: st.SearchStrategy, max_b: int) -> st.SearchStrategy:
    return st.one_of(
        st.builds(Not, children),
        st.builds(And, children, children),
        st.builds(Or, children, children),
        st.builds(Implies, children, children),
        st.builds(lambda ab, c: Eventually(*ab, c), bounds(max_b), children),
        st.builds(lambda ab, c: Always(*ab, c), bounds(max_b), children),
        st.builds(lambda ab, left, right: Until(*ab, left, right), bounds(max_b), children, children),
    )


def formulas(max_leaves: int = 8, max_b: int = 12) -> st.SearchStrategy:
    """Random formula trees of every operator, bounds up to ``max_b`` steps."""
    return st.recursive(predicates, lambda c: _extend(c, max_b), max_leaves=max_leaves)
