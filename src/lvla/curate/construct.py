"""The curate outputs from rollouts and robustness: :func:`curate` and the dataset statistics."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from lvla.curate.datasets import demos, pretrain_pairs
from lvla.curate.entries import EntryCounts, EntryError, choose_entries, initial_states, task_feasibility, usable
from lvla.curate.groups import candidates, rollout_groups, start_cells
from lvla.curate.rules import PairRule, SelectionRule, cap_per_group, informative, label, match_pairs
from lvla.errors import ParamsError

PAPER_COUNTS = {
    "formula_groups": 1449,
    "distinct_formulas": 1224,
    "structures": 87,
    "satisfying_rollouts": 8886,
    "satisfying_with_counterexample": 6754,
    "preference_pairs": 13494,
    "entries": {"seen": 60, "unseen_parameter": 99, "unseen_structure": 56},
}


class CurateError(ParamsError):
    """A rule removed everything; the message says which rule and which param to relax."""


@dataclass(frozen=True)
class CurateConfig:
    """Everything the curate stage's rules read."""

    start_cells: tuple[int, int, int]  # the neighbourhood rule's grid over S
    min_group_size: int
    selection: SelectionRule  # F
    pairs: PairRule  # G
    window_stride: int  # action-window starts W_i
    window_horizon: int | None  # W_i only up to this step (None: the whole flight)
    pretrain_pairs: int  # |S_pre|
    validation_fraction: float
    unseen_parameter_pairs: int
    entries: EntryCounts

    @classmethod
    def from_params(cls, curate: Any) -> CurateConfig:
        """From the ``curate`` params section."""
        p = curate.pretrain
        return cls(
            tuple(curate.start_cells),
            curate.min_group_size,
            SelectionRule.from_params(curate),
            PairRule.from_params(curate),
            curate.window_stride,
            curate.window_horizon,
            p.pairs,
            p.validation_fraction,
            p.unseen_parameter_pairs,
            EntryCounts.from_params(curate.entries),
        )


@dataclass
class Curated:
    groups: pd.DataFrame  # the retained formula-groups (C, φ)
    demos: pd.DataFrame  # D⁺
    pairs: pd.DataFrame  # P
    pretrain: pd.DataFrame  # S_pre
    entries: pd.DataFrame  # evaluation entries
    stats: dict


def _require(frame: pd.DataFrame, what: str, hint: str) -> pd.DataFrame:
    if frame.empty:
        raise CurateError(f"curate: {what}; relax {hint}")
    return frame


def curate(
    rollouts: pd.DataFrame,
    start_regions: dict[int, np.ndarray],
    robustness: pd.DataFrame,
    bank: pd.DataFrame,
    spec: CurateConfig,
    seed: int,
) -> Curated:
    """All curate outputs. ``rollouts``: traj_id, env_id, task_id, n_samples, sx, sy, sz (the start)."""
    regions = np.stack([start_regions[e] for e in rollouts["env_id"]])
    starts = rollouts[["sx", "sy", "sz"]].to_numpy()
    rollouts = rollouts.assign(cell=start_cells(starts, regions[:, 0], regions[:, 1], spec.start_cells))
    grouped = rollout_groups(rollouts, spec.start_cells, spec.min_group_size)
    _require(grouped, "no comparable group has enough rollouts", "curate.min_group_size or curate.start_cells")
    train_ids = bank.loc[bank["split"] == "train", "formula_id"].to_numpy()
    labelled = label(candidates(robustness, grouped, train_ids), spec.selection)
    combos = informative(labelled, spec.selection)
    _require(
        combos,
        "selection rule F keeps no group-formula combination",
        "curate.eps_sat / curate.eps_viol / curate.sat_fraction / curate.max_ambiguous_fraction",
    )
    pairs = match_pairs(labelled, combos, rollouts[["traj_id", "sx", "sy", "sz"]], spec.pairs)
    paired = combos.merge(pairs[["group_id", "formula_id"]].drop_duplicates())
    paired = _require(paired, "pair rule G admits no pair", "curate.max_start_distance")
    combos = cap_per_group(paired, spec.selection.max_formulas_per_group, seed)
    pairs = pairs.merge(combos[["group_id", "formula_id"]])
    lengths = rollouts.set_index("traj_id")["n_samples"]
    d_plus = demos(labelled, combos, lengths, spec.window_stride, spec.window_horizon)
    groups = _formula_groups(combos, grouped, pairs)
    pairs = _with_ids(pairs.merge(groups[["group_id", "env_id", "task_id"]].drop_duplicates(), on="group_id"))
    unseen_ids = bank.loc[bank["split"] == "unseen_parameter", "formula_id"].to_numpy()
    pretrain = pretrain_pairs(
        robustness,
        train_ids,
        unseen_ids,
        spec.pretrain_pairs,
        spec.validation_fraction,
        spec.unseen_parameter_pairs,
        seed,
    )
    entries = _entries(robustness, rollouts, bank, groups, start_regions, spec, seed)
    stats = _stats(groups, d_plus, pairs, bank, entries)
    return Curated(groups, d_plus, pairs, pretrain, entries, stats)


def _formula_groups(combos: pd.DataFrame, grouped: pd.DataFrame, pairs: pd.DataFrame) -> pd.DataFrame:
    where = grouped.groupby("group_id")[["env_id", "task_id", "cell"]].first().reset_index()
    n_pairs = pairs.groupby(["group_id", "formula_id"]).size().rename("n_pairs").reset_index()
    out = combos.merge(where, on="group_id").merge(n_pairs, on=["group_id", "formula_id"])
    out = out.sort_values(["group_id", "formula_id"]).reset_index(drop=True)
    return out.assign(formula_group_id=np.arange(len(out), dtype=np.int32))


def _with_ids(pairs: pd.DataFrame) -> pd.DataFrame:
    pairs = pairs.sort_values(["group_id", "formula_id", "pos_traj_id", "neg_traj_id"]).reset_index(drop=True)
    return pairs.assign(pair_id=np.arange(len(pairs), dtype=np.int32))


def _entries(
    robustness: pd.DataFrame,
    rollouts: pd.DataFrame,
    bank: pd.DataFrame,
    groups: pd.DataFrame,
    start_regions: dict[int, np.ndarray],
    spec: CurateConfig,
    seed: int,
) -> pd.DataFrame:
    counts = spec.entries
    feasible = usable(task_feasibility(robustness, rollouts), counts.max_sat_fraction)
    try:
        entries = choose_entries(feasible, bank, groups, counts, seed)
    except EntryError as err:
        raise CurateError(f"curate: {err}") from None
    states, seeds = initial_states(entries, start_regions, counts.initial_states, seed)
    return entries.assign(entry_id=np.arange(len(entries), dtype=np.int32), initial_states=states, seed=seeds)


def _stats(
    groups: pd.DataFrame, d_plus: pd.DataFrame, pairs: pd.DataFrame, bank: pd.DataFrame, entries: pd.DataFrame
) -> dict:
    structures = bank.set_index("formula_id").loc[groups["formula_id"].unique(), "structure_id"].nunique()
    ours = {
        "formula_groups": len(groups),
        "distinct_formulas": int(groups["formula_id"].nunique()),
        "structures": int(structures),
        "satisfying_rollouts": len(d_plus),
        "satisfying_with_counterexample": int(pairs[["pos_traj_id", "formula_id"]].drop_duplicates().shape[0]),
        "preference_pairs": len(pairs),
        "entries": {s: int((entries["split"] == s).sum()) for s in ("seen", "unseen_parameter", "unseen_structure")},
    }
    return {"ours": ours, "paper": PAPER_COUNTS}
