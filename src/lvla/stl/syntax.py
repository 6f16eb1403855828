"""The STL syntax tree: immutable nodes that know nothing of any semantics.

As in rtamt, the tree is apart from its semantics, so the exact monitor, the smooth
(differentiable) robustness and the syntax graph of the Logic Encoder all read the same tree.
Temporal bounds ``[a, b]`` are integer steps (10 Hz samples), ``0 <= a <= b``.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Literal, Union

Comparison = Literal["<=", ">="]


@dataclass(frozen=True, slots=True)
class Predicate:
    """π^μ: ``signal >= threshold`` (μ = g - c) or ``signal <= threshold`` (μ = c - g)."""

    signal: str
    op: Comparison
    threshold: float

    def __post_init__(self) -> None:
        if self.op not in ("<=", ">="):
            raise ValueError(f"predicate comparison must be '<=' or '>=', got {self.op!r}")
        if not math.isfinite(self.threshold):
            raise ValueError(f"predicate threshold must be finite, got {self.threshold!r}")


@dataclass(frozen=True, slots=True)
class Not:
    """¬φ."""

    child: Formula


@dataclass(frozen=True, slots=True)
class And:
    """φ1 ∧ φ2."""

    left: Formula
    right: Formula


@dataclass(frozen=True, slots=True)
class Or:
    """φ1 ∨ φ2."""

    left: Formula
    right: Formula


@dataclass(frozen=True, slots=True)
class Implies:
    """φ1 ⇒ φ2 (robustness max(-ρ1, ρ2))."""

    left: Formula
    right: Formula


def _check_bounds(a: int, b: int) -> None:
    if isinstance(a, bool) or isinstance(b, bool) or not isinstance(a, int) or not isinstance(b, int):
        raise ValueError(f"temporal bounds must be integer steps, got [{a!r}, {b!r}]")
    if not 0 <= a <= b:
        raise ValueError(f"temporal bounds must satisfy 0 <= a <= b, got [{a}, {b}]")


@dataclass(frozen=True, slots=True)
class Eventually:
    """F_[a,b] φ."""

    a: int
    b: int
    child: Formula

    def __post_init__(self) -> None:
        _check_bounds(self.a, self.b)


@dataclass(frozen=True, slots=True)
class Always:
    """G_[a,b] φ."""

    a: int
    b: int
    child: Formula

    def __post_init__(self) -> None:
        _check_bounds(self.a, self.b)


@dataclass(frozen=True, slots=True)
class Until:
    """φ1 U_[a,b] φ2."""

    a: int
    b: int
    left: Formula
    right: Formula

    def __post_init__(self) -> None:
        _check_bounds(self.a, self.b)


Formula = Union[Predicate, Not, And, Or, Implies, Eventually, Always, Until]  # noqa: UP007 (runtime alias)
BINARY_BOOLEAN = (And, Or, Implies)
TEMPORAL = (Eventually, Always, Until)


def children(f: Formula) -> tuple[Formula, ...]:
    """Operands of a node, left to right."""
    if isinstance(f, Predicate):
        return ()
    if isinstance(f, Not | Eventually | Always):
        return (f.child,)
    return (f.left, f.right)


def walk(f: Formula) -> Iterator[Formula]:
    """Every node of the tree, parents before children (pre-order, left to right)."""
    yield f
    for c in children(f):
        yield from walk(c)


def horizon(f: Formula) -> int:
    """The formula length H^φ: samples after τ needed to evaluate φ at τ (paper appendix)."""
    if isinstance(f, Predicate):
        return 0
    if isinstance(f, Not):
        return horizon(f.child)
    if isinstance(f, Eventually | Always):
        return f.b + horizon(f.child)
    if isinstance(f, Until):
        return f.b + max(horizon(f.left), horizon(f.right))
    return max(horizon(f.left), horizon(f.right))


def signals_of(f: Formula) -> set[str]:
    """Signal names used by the predicates of ``f``."""
    return {n.signal for n in walk(f) if isinstance(n, Predicate)}


def size(f: Formula) -> int:
    """Number of nodes."""
    return sum(1 for _ in walk(f))


def depth(f: Formula) -> int:
    """Height of the tree (a predicate has depth 1), computed without recursion."""
    best, stack = 0, [(f, 1)]
    while stack:
        node, d = stack.pop()
        best = max(best, d)
        stack.extend((c, d + 1) for c in children(node))
    return best
