"""Stage `report`: the paper's tables and figures from the evaluation, ours beside the paper's printed numbers."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
from _common import run_stage

from lvla import config
from lvla.artifacts import ArtifactError, read_json, read_parquet, read_table, write_json
from lvla.crate.tables import TRAJECTORIES_SCHEMA
from lvla.curate.tables import ENTRIES_SCHEMA
from lvla.evaluate.metrics import paired_difference
from lvla.evaluate.tables import ROLLOUTS_SCHEMA
from lvla.report import figures
from lvla.report.readme import report_readme
from lvla.report.tables import (
    MAIN_METHODS,
    SPLITS,
    ablation_tables,
    dataset_table,
    main_table,
    safety_table,
    write_table,
)
from lvla.report.tasks_figure import warehouse_tasks_figure
from lvla.scenes.tables import ENVS_SCHEMA, TASKS_SCHEMA, tasks_from_table, warehouses_from_table
from lvla.seeds import derive_seed
from lvla.stl.tables import BANK_SCHEMA

ART, REPORTS = Path("artifacts"), Path("reports")
PAPER = Path("paper/results.json")


def _paper() -> dict:
    if not PAPER.is_file():
        raise ArtifactError(f"missing {PAPER}: the paper's printed numbers are part of the repository; restore it "
                            "with `git checkout -- paper/results.json`")  # fmt: skip
    return read_json(PAPER, "the repository (git checkout)")


def _evaluations(methods: list[str]) -> tuple[dict, dict[str, pd.DataFrame]]:
    metrics = {m: read_json(REPORTS / "metrics" / f"{m}.json", f"eval@{m}") for m in methods}
    rollouts = {m: read_parquet(ART / "eval" / m / "rollouts.parquet", ROLLOUTS_SCHEMA, f"eval@{m}") for m in methods}
    return metrics, rollouts


def _dataset_counts(entries: pd.DataFrame, bank: pd.DataFrame, trajectories: pa.Table) -> dict[str, float]:
    """Our values of the paper's dataset_counts keys."""
    stats = read_json(ART / "curate/stats.json", "curate")["ours"]
    counts = {"trajectories_D": len(trajectories), "environments": len(set(trajectories.column("env_id").to_pylist())),
              "nl_tasks": len(set(trajectories.column("task_id").to_pylist())),
              "structural_templates": bank.structure_id.nunique(),
              "held_out_structures": bank.query("split == 'unseen_structure'").structure_id.nunique(),
              "formula_groups": stats["formula_groups"], "distinct_formulas_in_groups": stats["distinct_formulas"],
              "structures_in_groups": stats["structures"], "satisfying_rollouts_D_plus": stats["satisfying_rollouts"],
              "satisfying_with_counterexample": stats["satisfying_with_counterexample"],
              "preference_pairs_P": stats["preference_pairs"],
              "unseen_structure_formulas": entries.query("split == 'unseen_structure'").formula_id.nunique(),
              "initial_states_per_entry": int(np.median([len(s) for s in entries.initial_states]))}  # fmt: skip
    for split in SPLITS:
        counts[f"eval_entries_{split}"] = int((entries.split == split).sum())
    return counts


def _paired(rollouts: dict[str, pd.DataFrame], params: config.Params) -> dict:
    """logic_vla − stl_sft and logic_vla − base in STL sat (points), per split and overall, same entries and starts."""
    out, e = {}, params.eval
    for other in ("stl_sft", "base"):
        a, b = rollouts["logic_vla"], rollouts[other]
        seed = derive_seed(params.seed, "report", "paired", other) % 2**32
        per = {"all": paired_difference(a, b, seed, "stl_sat", e.bootstrap_resamples, e.confidence)}
        for split in SPLITS:
            per[split] = paired_difference(a[a.split == split], b[b.split == split], seed, "stl_sat",
                                           e.bootstrap_resamples, e.confidence)  # fmt: skip
        out[f"logic_vla_vs_{other}"] = per
    return out


def _scene(art: Path) -> tuple[dict, dict]:
    warehouses = {w.env_id: w for w in warehouses_from_table(read_table(art / "scenes/envs.parquet", ENVS_SCHEMA,
                                                                        "scenes"))}  # fmt: skip
    tasks = {(t.env_id, t.task_id): t for t in tasks_from_table(read_table(art / "scenes/tasks.parquet",
                                                                          TASKS_SCHEMA, "scenes"))}  # fmt: skip
    return warehouses, tasks


def _examples(entries: pd.DataFrame, rollouts: dict, warehouses: dict, tasks: dict, texts: dict, n: int) -> list:
    """``n`` entries, preferring those where Logic-VLA satisfies more often than base (deterministic order)."""
    base, lv = (rollouts[m].groupby("entry_id").stl_sat.mean() for m in ("base", "logic_vla"))
    gain = (lv - base).sort_values(ascending=False, kind="stable")
    out = []
    for entry_id in gain.index[:n]:
        row = entries.set_index("entry_id").loc[entry_id]
        runs = {}
        for m in ("base", "logic_vla"):
            mine = rollouts[m][rollouts[m].entry_id == entry_id]
            runs[m] = [(np.asarray(t.tolist()), rho) for t, rho in zip(mine.trajectory, mine.rho, strict=True)]
        out.append({"warehouse": warehouses[int(row.env_id)], "task": tasks[(int(row.env_id), int(row.task_id))],
                    "formula": texts[int(row.formula_id)], "split": row.split, "paths": runs})  # fmt: skip
    return out


def report(params: config.Params, tracker: Any) -> str:
    methods = list(params.train.methods)
    paper = _paper()
    metrics, rollouts = _evaluations(methods)
    entries = read_table(ART / "curate/eval_entries.parquet", ENTRIES_SCHEMA, "curate").to_pandas()
    bank = read_table(ART / "formulas/bank.parquet", BANK_SCHEMA, "formulas").to_pandas()
    trajectories = read_table(ART / "crate/trajectories.parquet", TRAJECTORIES_SCHEMA, "crate")
    try:
        tables = [main_table(metrics, paper), safety_table(metrics, paper), *ablation_tables(metrics, paper),
                  dataset_table(_dataset_counts(entries, bank, trajectories), paper)]  # fmt: skip
    except KeyError as err:
        raise ArtifactError(f"report: {err.args[0]}") from None
    written = [p for t in tables for p in write_table(t, REPORTS / "tables")]
    paired = _paired(rollouts, params)
    write_json(paired, REPORTS / "paired_comparisons.json")
    warehouses, tasks = _scene(ART)
    texts = dict(zip(bank.formula_id, bank.text, strict=True))
    fig = REPORTS / "figures"
    pictures = [warehouse_tasks_figure(warehouses[min(warehouses)], tasks.values(), trajectories, fig / "tasks.png"),
                figures.ablation_bars(metrics, paper, fig / "ablations.png"),
                figures.rho_histograms({m: rollouts[m] for m in methods}, fig / "rho_histograms.png"),
                figures.rollouts_figure(_examples(entries, rollouts, warehouses, tasks, texts,
                                                  params.report.rollout_examples), fig / "rollouts.png")]  # fmt: skip
    report_readme(REPORTS / "README.md", tables, metrics, paired, pictures, params.eval.confidence)
    tracker.log_metrics({f"{k}/{s}": v["difference"] for k, per in paired.items() for s, v in per.items()})
    for path in [*written, *pictures, REPORTS / "README.md"]:
        tracker.log_artifact(path)
    lv = metrics["logic_vla"]
    sat = ", ".join(f"{s} {lv[s]['stl_sat']:.1f}%" for s in SPLITS if s in lv)
    return (
        f"{len(tables)} tables, {len(pictures)} figures; Logic-VLA STL sat {sat} ({len(MAIN_METHODS)} compared methods)"
    )


if __name__ == "__main__":
    run_stage("report", ("seed", "eval", "report", "train"), report)
