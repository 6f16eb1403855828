"""The report's verdict, computed from the numbers: does our run reproduce the paper's findings?

The paper's two findings (Table I), checked on every split:

1. Logic-VLA has the highest STL satisfaction of the five compared methods, with NL task success
   near the base policy's (within ``TASK_TOLERANCE`` points);
2. smooth robust semantics trade task success for satisfaction along the whole chain STL-SFT → Smooth 1× →
   Smooth 2× (λ_ρ = 0, λ, 2λ): each step satisfies at least as many formulas and completes at most as many tasks,
   and Smooth 2× differs from STL-SFT in both (the paper: 61.7 → 76.2 → 78.8 % and 87.2 → 68.5 → 45.0 % on Seen).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import pyarrow as pa

from lvla.evaluate.metrics import paired_difference
from lvla.report.tables import MAIN_METHODS, METHOD_NAMES, SPLIT_NAMES, SPLITS
from lvla.seeds import derive_seed

TASK_TOLERANCE = 5.0  # points of NL task success that still count as "near base"
MEANINGFUL_TASK = 20.0  # below this base NL task success (%), task-success comparisons say little


def highest_stl_sat(metrics: Mapping, split: str) -> str:
    """The main method with the highest STL Sat on ``split``."""
    return max(MAIN_METHODS, key=lambda m: metrics[m][split]["stl_sat"])


def finding_logic_vla(metrics: Mapping) -> tuple[bool, str]:
    parts, holds = [], True
    for split in SPLITS:
        lv, base = metrics["logic_vla"][split], metrics["base"][split]
        best = highest_stl_sat(metrics, split)
        near = abs(lv["nl_task"] - base["nl_task"]) <= TASK_TOLERANCE
        holds &= best == "logic_vla" and near
        rank = (
            "highest"
            if best == "logic_vla"
            else f"highest is {METHOD_NAMES[best]} at {metrics[best][split]['stl_sat']:.1f}%"
        )
        parts.append(
            f"{SPLIT_NAMES[split]}: Logic-VLA {lv['stl_sat']:.1f}% STL Sat ({rank}), "
            f"NL task {lv['nl_task']:.1f}% vs base {base['nl_task']:.1f}%"
        )
    return holds, "; ".join(parts)


def finding_smooth(metrics: Mapping) -> tuple[bool, str]:
    parts, holds = [], True
    for split in SPLITS:
        sft, s1, s2 = (metrics[m][split] for m in ("stl_sft", "smooth_1x", "smooth_2x"))
        trade = s2["stl_sat"] > sft["stl_sat"] and s2["nl_task"] < sft["nl_task"]
        sat_order = sft["stl_sat"] <= s1["stl_sat"] <= s2["stl_sat"]
        task_order = sft["nl_task"] >= s1["nl_task"] >= s2["nl_task"]
        holds &= trade and sat_order and task_order
        sat = " → ".join(f"{m['stl_sat']:.1f}" for m in (sft, s1, s2))
        task = " → ".join(f"{m['nl_task']:.1f}" for m in (sft, s1, s2))
        parts.append(f"{SPLIT_NAMES[split]}: STL Sat {sat}%, NL task {task}%")
    return holds, "; ".join(parts)


def verdict(metrics: Mapping) -> str:
    """One paragraph: each finding, whether it holds on every split, and the numbers it rests on."""
    lv, lv_text = finding_logic_vla(metrics)
    sm, sm_text = finding_smooth(metrics)
    status = {True: "reproduced", False: "not reproduced"}
    overall = (
        "Our run reproduces both of the paper's findings."
        if lv and sm
        else "Our run reproduces one of the paper's two findings."
        if lv or sm
        else "Our run reproduces neither of the paper's findings."
    )
    low = [SPLIT_NAMES[s] for s in SPLITS if metrics["base"][s]["nl_task"] < MEANINGFUL_TASK]
    caveat = (
        f" Caveat: the base policy completes the NL task in under {MEANINGFUL_TASK:.0f}% of rollouts on "
        f"{', '.join(low)}, so the task-success halves of both findings compare numbers near zero and "
        "say little; the satisfaction halves stand on their own."
        if low
        else ""
    )
    return (
        f"{overall} (1) *Logic-VLA has the highest STL satisfaction with task success near base* "
        f"(within {TASK_TOLERANCE:.0f} points) — {status[lv]}. {lv_text}. (2) *Smooth robust semantics trade "
        f"task success for satisfaction* (STL-SFT → Smooth 1× → Smooth 2×) — {status[sm]}. {sm_text}." + caveat
    )


FRESH = "seen_fresh"  # the Seen entries after those that chose the swept settings


def fresh_seen(rollouts: pd.DataFrame, selection_entries: int) -> pd.DataFrame:
    """The Seen rollouts of every entry after the first ``selection_entries`` of the split (by entry id, the order
    curate appends them in), i.e. of entries no sweep chose on."""
    seen = rollouts[rollouts.split == "seen"]
    ids = np.sort(seen.entry_id.unique())
    return seen[seen.entry_id.isin(ids[selection_entries:])]


def paired_comparisons(
    rollouts: Mapping[str, pd.DataFrame],
    comparisons: Sequence[tuple[str, str]],
    seed: int,
    resamples: int,
    level: float,
    selection_entries: int,
) -> dict[str, dict]:
    """``a − b`` in STL Sat (points) for each (a, b), overall and per split, on the same (entry, start) rollouts.

    Where the Seen split has entries after its first ``selection_entries`` (those the sweeps chose on), the
    comparison is also given on those alone (key :data:`FRESH`): a Seen estimate free of the selection's luck.
    """
    out = {}
    for a_name, b_name in comparisons:
        a, b = rollouts[a_name], rollouts[b_name]
        pair_seed = derive_seed(seed, "report", "paired", b_name) % 2**32
        per = {"all": paired_difference(a, b, pair_seed, "stl_sat", resamples, level)}
        for split in SPLITS:
            per[split] = paired_difference(
                a[a.split == split], b[b.split == split], pair_seed, "stl_sat", resamples, level
            )
        fresh_a, fresh_b = fresh_seen(a, selection_entries), fresh_seen(b, selection_entries)
        if selection_entries > 0 and len(fresh_a):
            per[FRESH] = paired_difference(fresh_a, fresh_b, pair_seed, "stl_sat", resamples, level)
        out[f"{a_name}_vs_{b_name}"] = per
    return out


def dataset_counts(entries: pd.DataFrame, bank: pd.DataFrame, trajectories: pa.Table, stats: Mapping) -> dict:
    """Our values of the paper's dataset_counts keys (``stats``: the curate stage's ``ours`` counts)."""
    counts = {
        "trajectories_D": len(trajectories),
        "environments": len(set(trajectories.column("env_id").to_pylist())),
        "nl_tasks": len(set(trajectories.column("task_id").to_pylist())),
        "structural_templates": bank.structure_id.nunique(),
        "held_out_structures": bank.query("split == 'unseen_structure'").structure_id.nunique(),
        "formula_groups": stats["formula_groups"],
        "distinct_formulas_in_groups": stats["distinct_formulas"],
        "structures_in_groups": stats["structures"],
        "satisfying_rollouts_D_plus": stats["satisfying_rollouts"],
        "satisfying_with_counterexample": stats["satisfying_with_counterexample"],
        "preference_pairs_P": stats["preference_pairs"],
        "unseen_structure_formulas": entries.query("split == 'unseen_structure'").formula_id.nunique(),
        "initial_states_per_entry": int(np.median([len(s) for s in entries.initial_states])),
    }
    for split in SPLITS:
        counts[f"eval_entries_{split}"] = int((entries.split == split).sum())
    return counts
