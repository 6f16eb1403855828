"""Evaluation entries: (NL task, formula, environment, N initial states), for the three splits.

* Seen: drawn from the retained formula-groups (the formulas post-training saw, in their group's
  environment and task).
* Unseen Parameter: the bank's fresh-parameter formulas of the training structures, structures
  taken round-robin in a seeded order so every structure is covered before any repeats.
* Unseen Structure: formulas of the held-out structures, round-robin over those formulas.

Every entry is feasible for its task (at least one demonstration of that environment and task
satisfies the formula, ρ >= 0) and non-trivial (at most ``max_sat_fraction`` of them do; a formula
every demonstration satisfies would be met by an STL-blind policy for free). Initial states are
drawn uniformly from the environment's start region S with the entry's own seed. Entries are
prefix-stable: raising a split's count appends entries to it and keeps the others.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np
import pandas as pd

from lvla.errors import ParamsError
from lvla.seeds import derive_seed, row_keys


@dataclass(frozen=True)
class EntryCounts:
    """Evaluation entries per split, initial states per entry, and the triviality bound."""

    seen: int
    unseen_parameter: int
    unseen_structure: int
    initial_states: int
    max_sat_fraction: float

    @classmethod
    def from_params(cls, entries: Any) -> EntryCounts:
        """From the ``curate.entries`` params section."""
        return cls(**{f.name: getattr(entries, f.name) for f in fields(cls)})


class EntryError(ParamsError):
    """Not enough feasible, non-trivial candidates for the requested entries of a split."""


def task_feasibility(robustness: pd.DataFrame, rollouts: pd.DataFrame) -> pd.DataFrame:
    """(env_id, task_id, formula_id, n, n_satisfying) over all demonstrations, ρ >= 0 counting."""
    rows = robustness.merge(rollouts[["traj_id", "env_id", "task_id"]], on="traj_id")
    rows = rows.assign(ok=rows["rho"] >= 0)
    return (
        rows.groupby(["env_id", "task_id", "formula_id"])
        .agg(n=("ok", "size"), n_satisfying=("ok", "sum"))
        .reset_index()
    )


def usable(feasibility: pd.DataFrame, max_sat_fraction: float) -> pd.DataFrame:
    """The feasible and non-trivial (env, task, formula) combinations."""
    frac = feasibility["n_satisfying"] / feasibility["n"]
    return feasibility[(feasibility["n_satisfying"] >= 1) & (frac <= max_sat_fraction)]


def round_robin(candidates: pd.DataFrame, key: str, count: int, seed: int, stage: str) -> pd.DataFrame:
    """``count`` distinct candidate rows, cycling over the values of ``key`` in a seeded order.

    Rows and key values are ordered by per-item seeded keys, not permutations, so one candidate more or
    less moves only the picks of its own key value.
    """
    ids = [candidates[c].to_numpy() for c in ("env_id", "task_id", "formula_id")]
    ranked = candidates.assign(_key=row_keys(seed, stage, *ids)).sort_values("_key", kind="stable")
    pools = {k: rows.drop(columns="_key") for k, rows in ranked.groupby(key, sort=True)}
    values = np.array(sorted(pools))
    order = values[np.argsort(row_keys(seed, f"{stage}/{key}", values), kind="stable")].tolist()
    picked, depth = [], 0
    while len(picked) < count and any(depth < len(p) for p in pools.values()):
        for k in order:
            if depth < len(pools[k]) and len(picked) < count:
                picked.append(pools[k].iloc[depth])
        depth += 1
    return pd.DataFrame(picked, columns=candidates.columns).reset_index(drop=True)


def choose_entries(
    feasible: pd.DataFrame, bank: pd.DataFrame, seen_combos: pd.DataFrame, counts: EntryCounts, seed: int
) -> pd.DataFrame:
    """(split, env_id, task_id, formula_id) for every entry; raises EntryError when a split falls short."""
    with_bank = feasible.merge(bank[["formula_id", "split", "structure_id"]], on="formula_id")
    seen = with_bank.merge(seen_combos[["env_id", "task_id", "formula_id"]].drop_duplicates())
    plan = [
        ("seen", seen[seen["split"] == "train"], "formula_id", counts.seen),
        (
            "unseen_parameter",
            with_bank[with_bank["split"] == "unseen_parameter"],
            "structure_id",
            counts.unseen_parameter,
        ),
        (
            "unseen_structure",
            with_bank[with_bank["split"] == "unseen_structure"],
            "formula_id",
            counts.unseen_structure,
        ),
    ]
    out = []
    for split, pool, key, count in plan:
        chosen = round_robin(pool, key, count, seed, f"curate/entries/{split}")
        if len(chosen) < count:
            raise EntryError(
                f"only {len(chosen)} feasible, non-trivial {split} entries exist, {count} requested: lower "
                f"curate.entries.{split} or raise curate.entries.max_sat_fraction"
            )
        out.append(chosen.assign(split=split))
    return pd.concat(out).reset_index(drop=True)[["split", "env_id", "task_id", "formula_id"]]


def initial_states(
    entries: pd.DataFrame, start_regions: dict[int, np.ndarray], n: int, seed: int
) -> tuple[list[np.ndarray], list[int]]:
    """Per entry, ``n`` starts uniform in its environment's S (2, 3), and the seed they came from.

    The seed is derived from the entry's split and its rank within the split, so raising one split's count
    adds entries there and leaves every existing entry (of any split) with its starts and seed.
    """
    states, seeds = [], []
    rank = entries.groupby("split", sort=False).cumcount()
    for i, row in entries.iterrows():
        entry_seed = derive_seed(seed, "curate", "initial_states", row["split"], int(rank[i]))
        region = start_regions[int(row["env_id"])]
        states.append(np.random.default_rng(entry_seed).uniform(region[0], region[1], size=(n, 3)))
        seeds.append(entry_seed)
    return states, seeds
