"""Stage `curate`: formula-groups, satisfying demonstrations D+, preference pairs P, S_pre, evaluation entries."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from _common import run_stage

from lvla import config
from lvla.artifacts import read_table, write_json, write_parquet
from lvla.crate.tables import TRAJECTORIES_SCHEMA
from lvla.curate.construct import CurateError, CurateSpec, curate
from lvla.curate.entries import EntryCounts
from lvla.curate.rules import PairRule, SelectionRule
from lvla.curate.tables import (
    DEMOS_SCHEMA,
    ENTRIES_SCHEMA,
    GROUPS_SCHEMA,
    PAIRS_SCHEMA,
    PRETRAIN_SCHEMA,
    to_table,
)
from lvla.monitor.tables import ROBUSTNESS_SCHEMA
from lvla.scenes.tables import ENVS_SCHEMA
from lvla.stl.tables import BANK_SCHEMA

OUT = Path("artifacts/curate")


def _spec(c: config.CurateConfig) -> CurateSpec:
    selection = SelectionRule(c.eps_sat, c.eps_viol, c.min_satisfying, c.min_violating, tuple(c.sat_fraction),
                              c.max_ambiguous_fraction, c.max_formulas_per_group)  # fmt: skip
    e = c.entries
    entries = EntryCounts(e.seen, e.unseen_parameter, e.unseen_structure, e.initial_states, e.max_sat_fraction)
    return CurateSpec(tuple(c.start_cells), c.min_group_size, selection,
                      PairRule(c.max_start_distance, c.max_pairs_per_positive), c.window_stride, c.pretrain.pairs,
                      c.pretrain.validation_fraction, c.pretrain.unseen_parameter_pairs, entries)  # fmt: skip


def _rollouts() -> pd.DataFrame:
    columns = ["traj_id", "env_id", "task_id", "n_samples", "position"]
    table = read_table(Path("artifacts/crate/trajectories.parquet"), TRAJECTORIES_SCHEMA, "crate", columns=columns)
    frame = table.select(columns[:4]).to_pandas()
    first = np.stack([np.asarray(p[0]) for p in table.column("position").to_pylist()])
    return frame.assign(sx=first[:, 0], sy=first[:, 1], sz=first[:, 2])


def curate_stage(params: config.Params, tracker: Any) -> str:
    envs = read_table(Path("artifacts/scenes/envs.parquet"), ENVS_SCHEMA, "scenes").to_pylist()
    regions = {e["env_id"]: np.array([e["start_lo"], e["start_hi"]]) for e in envs}
    robustness = read_table(Path("artifacts/monitor/robustness.parquet"), ROBUSTNESS_SCHEMA, "monitor").to_pandas()
    bank = read_table(Path("artifacts/formulas/bank.parquet"), BANK_SCHEMA, "formulas").to_pandas()
    try:
        out = curate(_rollouts(), regions, robustness, bank, _spec(params.curate), params.seed)
    except CurateError as err:
        raise config.ParamsError(str(err)) from None
    for name, frame, schema in (("groups", out.groups, GROUPS_SCHEMA), ("demos", out.demos, DEMOS_SCHEMA),
                                ("pairs", out.pairs, PAIRS_SCHEMA), ("pretrain", out.pretrain, PRETRAIN_SCHEMA),
                                ("eval_entries", out.entries, ENTRIES_SCHEMA)):  # fmt: skip
        write_parquet(to_table(frame, schema), OUT / f"{name}.parquet", schema)
    write_json(out.stats, OUT / "stats.json")
    ours = out.stats["ours"]
    tracker.log_metrics({k: float(v) for k, v in ours.items() if not isinstance(v, dict)})
    tracker.log_artifact(OUT / "stats.json")
    return (
        f"{ours['formula_groups']} formula-groups over {ours['distinct_formulas']} formulas and {ours['structures']} "
        f"structures; D+ {ours['satisfying_rollouts']} ({ours['satisfying_with_counterexample']} with a "
        f"counterexample), {ours['preference_pairs']} pairs; entries {ours['entries']}"
    )


if __name__ == "__main__":
    run_stage("curate", ("seed", "curate"), curate_stage)
