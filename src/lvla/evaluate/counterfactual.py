"""The swapped-formula counterfactual: does the policy read the formula it is given?

Each entry is rolled out a second time with the same initial states, seeds and instruction, but the policy is
given the formula of another entry of the same split (drawn from the split's sorted formula pool with a seed of
the entry: the same for every method, though adding entries to a split can change it), and the rollout is scored on
the entry's *own* formula. A policy that conditions on φ satisfies its own formula more often when given it than
when given another, so STL Sat(true φ) − STL Sat(swapped φ), paired on (entry, initial state), measures how much
of its satisfaction comes from reading φ. An STL-blind policy flies identical rollouts both times (same batch, same
seeds, no input that differs), so its swapped rollouts are its own and need not be flown again: its gap is 0.
"""

from __future__ import annotations

from dataclasses import replace

from lvla.evaluate.rollout import Entry
from lvla.seeds import rng_for


def swapped_entries(entries: dict[int, list[Entry]], seed: int) -> dict[int, list[Entry]]:
    """``entries`` (per warehouse) with each entry given another formula of its split, drawn uniformly from the
    split's distinct formulas other than its own; an entry whose split holds no other formula keeps its own."""
    pool: dict[str, list[str]] = {}
    for group in entries.values():
        for e in group:
            pool.setdefault(e.split, [])
            if e.formula not in pool[e.split]:
                pool[e.split].append(e.formula)
    out = {}
    for env, group in entries.items():
        out[env] = []
        for e in group:
            others = sorted(f for f in pool[e.split] if f != e.formula)
            given = others[int(rng_for(seed, "eval", "swap", e.entry_id).integers(len(others)))] if others else None
            out[env].append(replace(e, given_formula=given))
    return out


def swapped_count(entries: dict[int, list[Entry]]) -> dict[str, int]:
    """Per split: how many entries were given a formula other than their own."""
    counts: dict[str, int] = {}
    for group in entries.values():
        for e in group:
            counts[e.split] = counts.get(e.split, 0) + int(e.given_formula not in (None, e.formula))
    return dict(sorted(counts.items()))


def reads_formula(spec_input: str) -> bool:
    """Whether a policy with this ``spec_input`` is given φ at all (``none``: STL-blind, its swapped rollouts are
    bit for bit its own)."""
    return spec_input != "none"
