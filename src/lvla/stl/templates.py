"""The 90 structural templates of P_STL and the sampler of their parameters.

Enumeration rule (deterministic; ids are positions in this order):

* A *temporal word* is one of the compositions W = (F, G, FG, GF, FGF, GFG), outermost
  operator first, e.g. FG(π) = F_[a1,b1] G_[a2,b2] π.
* Ids 0-17, *singles*: for each word w in W, for each atom in (π, π ∧ π, π ∨ π):
  w(atom). The Boolean inside the innermost operator gives box- and slab-shaped regions
  ("eventually inside x ∈ [1, 2] and z >= 1").
* Ids 18-89, *pairs*: for each junction in (∧, ∨), for each w1 in W, for each w2 in W:
  w1(π) junction w2(π).

6·3 + 2·6·6 = 90. The ordered product makes 15 mirror pairs per junction (w1 ∧ w2 and
w2 ∧ w1 are the same requirement with operands swapped). Held-out structures for the
Unseen Structure split are therefore drawn only from the 30 structures that are their own
mirror (every single and every w ∧ w, w ∨ w), so no training structure is a held-out one
in disguise.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvla.stl.syntax import Always, And, Eventually, Formula, Or, Predicate

WORDS: tuple[str, ...] = ("F", "G", "FG", "GF", "FGF", "GFG")
ATOMS: tuple[str, ...] = ("pred", "and", "or")
JUNCTIONS: tuple[str, ...] = ("and", "or")
_SYMBOL = {"pred": "p", "and": "p&p", "or": "p|p"}


@dataclass(frozen=True)
class Structure:
    """One structural template: 1 or 2 temporal words, an atom shape, a junction for pairs."""

    id: int
    words: tuple[str, ...]
    atom: str = "pred"  # innermost argument of a single: pred | and | or
    junction: str | None = None  # Boolean between the two terms of a pair: and | or

    @property
    def name(self) -> str:
        if self.junction is None:
            return f"{self.words[0]}({_SYMBOL[self.atom]})"
        sym = "&" if self.junction == "and" else "|"
        return f"{self.words[0]}(p){sym}{self.words[1]}(p)"

    @property
    def self_mirror(self) -> bool:
        """True when swapping the operands of the top-level junction gives the same structure."""
        return self.junction is None or self.words[0] == self.words[1]

    @property
    def n_temporal(self) -> int:
        return sum(len(w) for w in self.words)


def _enumerate() -> tuple[Structure, ...]:
    out: list[Structure] = []
    for word in WORDS:
        for atom in ATOMS:
            out.append(Structure(len(out), (word,), atom=atom))
    for junction in JUNCTIONS:
        for w1 in WORDS:
            for w2 in WORDS:
                out.append(Structure(len(out), (w1, w2), junction=junction))
    return tuple(out)


STRUCTURES: tuple[Structure, ...] = _enumerate()
N_STRUCTURES = len(STRUCTURES)  # 90
N_SELF_MIRROR_STRUCTURES = sum(s.self_mirror for s in STRUCTURES)  # 30


def held_out_structures(n: int, rng: np.random.Generator) -> list[int]:
    """Ids of ``n`` held-out structures, drawn from the self-mirror ones, sorted."""
    candidates = [s.id for s in STRUCTURES if s.self_mirror]
    if not 0 <= n <= len(candidates):
        raise ValueError(f"held_out_structures must be in [0, {len(candidates)}], got {n}")
    return sorted(int(i) for i in rng.permutation(candidates)[:n])


@dataclass(frozen=True)
class SamplerRanges:
    """Parameter ranges of P_STL. Bounds are steps; thresholds are rounded to ``decimals``."""

    signals: tuple[str, ...]
    thresholds: dict[str, tuple[float, float]]
    max_horizon: int  # H^φ of every sampled formula stays <= this
    min_window: int  # every interval has b - a + 1 >= this
    decimals: int


def sample_formula(structure: Structure, ranges: SamplerRanges, rng: np.random.Generator) -> Formula:
    """Draw predicate signals, directions, thresholds and temporal bounds for ``structure``."""
    if structure.junction is None:
        return _term(structure.words[0], _atom(structure.atom, ranges, rng), ranges, rng)
    left = _term(structure.words[0], _predicate(ranges, rng), ranges, rng)
    right = _term(structure.words[1], _predicate(ranges, rng), ranges, rng)
    return And(left, right) if structure.junction == "and" else Or(left, right)


def _predicate(ranges: SamplerRanges, rng: np.random.Generator, signal: str | None = None) -> Predicate:
    signal = signal or str(rng.choice(ranges.signals))
    lo, hi = ranges.thresholds[signal]
    threshold = round(float(rng.uniform(lo, hi)), ranges.decimals)
    return Predicate(signal, ">=" if rng.random() < 0.5 else "<=", threshold)


def _atom(kind: str, ranges: SamplerRanges, rng: np.random.Generator) -> Formula:
    if kind == "pred":
        return _predicate(ranges, rng)
    # Two predicates on distinct signals (when the vocabulary allows), so neither is redundant.
    pair = rng.choice(ranges.signals, size=2, replace=len(ranges.signals) < 2)
    p, q = (_predicate(ranges, rng, str(s)) for s in pair)
    return And(p, q) if kind == "and" else Or(p, q)


def _term(word: str, atom: Formula, ranges: SamplerRanges, rng: np.random.Generator) -> Formula:
    """Wrap ``atom`` in the temporal operators of ``word`` with bounds whose sum fits the horizon."""
    bounds = _chain_bounds(len(word), ranges, rng)
    node = atom
    for op, (a, b) in zip(reversed(word), reversed(bounds), strict=True):
        node = Eventually(a, b, node) if op == "F" else Always(a, b, node)
    return node


def _chain_bounds(k: int, ranges: SamplerRanges, rng: np.random.Generator) -> list[tuple[int, int]]:
    """Bounds (a_i, b_i) of k nested operators with sum(b_i) <= max_horizon.

    The free budget max_horizon - k(min_window - 1) is split uniformly over the simplex
    (flat Dirichlet) between the k offsets a_i, the k extra window lengths and a slack term.
    """
    budget = ranges.max_horizon - k * (ranges.min_window - 1)
    shares = np.floor(rng.dirichlet(np.ones(2 * k + 1)) * budget).astype(int)  # floors sum to <= budget
    out = []
    for i in range(k):
        a = int(shares[2 * i])
        b = a + ranges.min_window - 1 + int(shares[2 * i + 1])
        out.append((a, b))
    return out
