"""Selection rule F (which group-formula combinations supervise) and pair rule G (matched counterexamples).

Clearly satisfying and violating subsets: C⁺_φ = {ρ >= ε⁺}, C⁻_φ = {ρ <= -ε⁻}; rollouts in between
are ambiguous and neither imitated nor contrasted.

F keeps (C, φ) when all of these hold, each for the reason given:
* |C⁺_φ| >= min_satisfying and |C⁻_φ| >= min_violating: there is something to imitate and something
  to contrast it with;
* the satisfied fraction |C⁺_φ| / |C| lies in ``sat_fraction``: a formula (nearly) every rollout of
  the group satisfies, or (nearly) none does, says nothing about behaviour the policy can choose;
* the ambiguous fraction is at most ``max_ambiguous_fraction``: a formula whose robustness hovers at
  zero for most of the group separates rollouts by noise, not by behaviour;
* at least one pair passes G (the paper requires M̃_{C,φ} ≠ ∅);
* at most ``max_formulas_per_group`` formulas per group, drawn with the group's own seed: keeps the
  supervision spread over groups instead of dominated by the groups most formulas split.

G admits (p⁺, p⁻) ∈ C⁺_φ × C⁻_φ when their initial states lie within ``max_start_distance`` (the
same start up to the neighbourhood, so the contrast is the behaviour, not the start); each p⁺ keeps
its ``max_pairs_per_positive`` nearest admissible p⁻ (ties broken by trajectory id).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np
import pandas as pd

from lvla.seeds import row_keys


@dataclass(frozen=True)
class SelectionRule:
    """F and the margins ε⁺, ε⁻ that define C⁺_φ and C⁻_φ."""

    eps_sat: float  # ε⁺
    eps_viol: float  # ε⁻
    min_satisfying: int
    min_violating: int
    sat_fraction: tuple[float, float]
    max_ambiguous_fraction: float
    max_formulas_per_group: int

    @classmethod
    def from_params(cls, curate: Any) -> SelectionRule:
        """From the ``curate`` params section."""
        return cls(
            **{f.name: getattr(curate, f.name) for f in fields(cls) if f.name != "sat_fraction"},
            sat_fraction=tuple(curate.sat_fraction),
        )


@dataclass(frozen=True)
class PairRule:
    """G."""

    max_start_distance: float  # m between the initial states of a pair
    max_pairs_per_positive: int

    @classmethod
    def from_params(cls, curate: Any) -> PairRule:
        """From the ``curate`` params section."""
        return cls(curate.max_start_distance, curate.max_pairs_per_positive)


def label(q0: pd.DataFrame, rule: SelectionRule) -> pd.DataFrame:
    """Q_0 with boolean columns ``satisfied`` (ρ >= ε⁺) and ``violated`` (ρ <= -ε⁻)."""
    return q0.assign(satisfied=q0["rho"] >= rule.eps_sat, violated=q0["rho"] <= -rule.eps_viol)


def informative(labelled: pd.DataFrame, rule: SelectionRule) -> pd.DataFrame:
    """(group_id, formula_id, n, n_satisfying, n_violating) of the combinations passing F's count criteria."""
    stats = labelled.groupby(["group_id", "formula_id"], sort=True).agg(
        n=("rho", "size"), n_satisfying=("satisfied", "sum"), n_violating=("violated", "sum")
    )
    frac = stats["n_satisfying"] / stats["n"]
    ambiguous = (stats["n"] - stats["n_satisfying"] - stats["n_violating"]) / stats["n"]
    keep = (
        (stats["n_satisfying"] >= rule.min_satisfying)
        & (stats["n_violating"] >= rule.min_violating)
        & (frac >= rule.sat_fraction[0])
        & (frac <= rule.sat_fraction[1])
        & (ambiguous <= rule.max_ambiguous_fraction)
    )
    return stats[keep].reset_index()


def match_pairs(labelled: pd.DataFrame, combos: pd.DataFrame, starts: pd.DataFrame, rule: PairRule) -> pd.DataFrame:
    """Pairs (group_id, formula_id, pos_traj_id, neg_traj_id, start_distance) admitted by G for ``combos``.

    ``starts``: traj_id and the initial state columns sx, sy, sz.
    """
    keys = ["group_id", "formula_id"]
    picked = labelled.merge(combos[keys], on=keys).merge(starts, on="traj_id")
    pos = picked[picked["satisfied"]][[*keys, "traj_id", "sx", "sy", "sz"]]
    neg = picked[picked["violated"]][[*keys, "traj_id", "sx", "sy", "sz"]]
    pairs = pos.merge(neg, on=keys, suffixes=("_pos", "_neg"))
    delta = pairs[["sx_pos", "sy_pos", "sz_pos"]].to_numpy() - pairs[["sx_neg", "sy_neg", "sz_neg"]].to_numpy()
    pairs = pairs.assign(start_distance=np.linalg.norm(delta, axis=1))
    pairs = pairs[pairs["start_distance"] <= rule.max_start_distance]
    pairs = pairs.sort_values([*keys, "traj_id_pos", "start_distance", "traj_id_neg"])
    pairs = pairs.groupby([*keys, "traj_id_pos"], sort=False).head(rule.max_pairs_per_positive)
    out = pairs.rename(columns={"traj_id_pos": "pos_traj_id", "traj_id_neg": "neg_traj_id"})
    return out[[*keys, "pos_traj_id", "neg_traj_id", "start_distance"]].reset_index(drop=True)


def cap_per_group(combos: pd.DataFrame, limit: int, seed: int) -> pd.DataFrame:
    """At most ``limit`` formulas per group: those with the smallest per-(group, formula) seeded keys.

    Keys rather than a permutation, so that admitting or dropping one formula changes at most one pick.
    """
    keys = row_keys(seed, "curate/group", combos["group_id"].to_numpy(), combos["formula_id"].to_numpy())
    ranked = combos.assign(_key=keys).sort_values(["group_id", "_key"], kind="stable")
    kept = ranked.groupby("group_id", sort=False).head(limit).sort_index().sort_values("group_id", kind="stable")
    return kept.drop(columns="_key").reset_index(drop=True)
