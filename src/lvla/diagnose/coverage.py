"""How much φ-contrast rule F's per-group cap leaves in D⁺ (`lvla diagnose coverage`).

A formula's meaning can only be learnt across the groups in which it labels rollouts: seen in one group, it is a
name for that group's satisfying routes. F admits every (group, φ) combination that separates the group and has a
pair under G, then keeps at most ``max_formulas_per_group`` of them per group, drawn by per-(group, formula) keys.
This measures, on the curate stage's own inputs and with its own rules, what each cap keeps: the combinations,
the distinct formulas, the groups per formula and D⁺'s size. ``shared`` ranks formulas by one key per formula
instead, so that every group prefers the same formulas (more groups per formula at the same D⁺ size).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from lvla.curate.construct import CurateConfig
from lvla.curate.datasets import demos
from lvla.curate.groups import candidates, rollout_groups, start_cells
from lvla.curate.rules import cap_per_group, informative, label, match_pairs
from lvla.seeds import row_keys

UNCAPPED = 0  # a cap of 0 in --caps: every admitted combination


def admitted(
    rollouts: pd.DataFrame,
    start_regions: dict[int, np.ndarray],
    robustness: pd.DataFrame,
    train_ids: np.ndarray,
    spec: CurateConfig,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(labelled Q_0, the combinations F and G admit before the cap), exactly as `curate` forms them."""
    regions = np.stack([start_regions[e] for e in rollouts["env_id"]])
    starts = rollouts[["sx", "sy", "sz"]].to_numpy()
    rollouts = rollouts.assign(cell=start_cells(starts, regions[:, 0], regions[:, 1], spec.start_cells))
    grouped = rollout_groups(rollouts, spec.start_cells, spec.min_group_size)
    labelled = label(candidates(robustness, grouped, train_ids), spec.selection)
    combos = informative(labelled, spec.selection)
    pairs = match_pairs(labelled, combos, rollouts[["traj_id", "sx", "sy", "sz"]], spec.pairs)
    return labelled, combos.merge(pairs[["group_id", "formula_id"]].drop_duplicates())


def shared_cap(combos: pd.DataFrame, limit: int, seed: int) -> pd.DataFrame:
    """At most ``limit`` formulas per group, ranked by one seeded key per formula (the same order in every group)."""
    keys = row_keys(seed, "curate/formula", combos["formula_id"].to_numpy())
    ranked = combos.assign(_key=keys).sort_values(["group_id", "_key"], kind="stable")
    return ranked.groupby("group_id", sort=False).head(limit).drop(columns="_key").reset_index(drop=True)


def coverage(combos: pd.DataFrame, d_plus_rows: int) -> dict[str, float]:
    """The φ-contrast a set of (group, φ) combinations holds."""
    per_formula = combos.groupby("formula_id").size()
    return {
        "combinations": len(combos),
        "groups": int(combos["group_id"].nunique()),
        "formulas": int(per_formula.size),
        "groups_per_formula_median": float(per_formula.median()),
        "groups_per_formula_mean": float(per_formula.mean()),
        "formulas_in_3_groups": int((per_formula >= 3).sum()),
        "d_plus_rows": d_plus_rows,
    }


def cap_table(
    labelled: pd.DataFrame,
    paired: pd.DataFrame,
    lengths: pd.Series,
    caps: Sequence[int],
    window_stride: int,
    seed: int,
) -> list[dict]:
    """One row per (selection, cap): curate's per-group keys, then the shared per-formula ranking."""
    rows = []
    for selection, pick in (("per_group", cap_per_group), ("shared", shared_cap)):
        for cap in caps:
            if selection == "shared" and cap == UNCAPPED:
                continue  # uncapped, both selections keep every combination
            kept = paired if cap == UNCAPPED else pick(paired, cap, seed)
            n_rows = len(demos(labelled, kept, lengths, window_stride))
            rows.append({"selection": selection, "cap": cap, **coverage(kept, n_rows)})
    return rows


def coverage_lines(rows: Sequence[dict], current: int) -> list[str]:
    """The printout of :func:`cap_table`; ``current`` is params' max_formulas_per_group."""
    lines = [
        "(group, φ) combinations F and G admit, and what each per-group cap keeps (curate.max_formulas_per_group "
        f"is {current}):",
        "| selection | cap | combinations | formulas | groups per formula (median / mean) | formulas in ≥ 3 groups "
        "| D⁺ rows |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        cap = "none" if r["cap"] == UNCAPPED else str(r["cap"])
        lines.append(
            f"| {r['selection']} | {cap} | {r['combinations']} | {r['formulas']} | "
            f"{r['groups_per_formula_median']:g} / {r['groups_per_formula_mean']:.2f} | {r['formulas_in_3_groups']} | "
            f"{r['d_plus_rows']} |"
        )
    return lines
