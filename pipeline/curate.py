"""Stage `curate`: formula-groups, satisfying demonstrations D+, preference pairs P, S_pre, evaluation entries."""

from __future__ import annotations

from types import SimpleNamespace

from _common import run_stage

from lvla import config
from lvla.artifacts import read_table, write_json, write_parquet
from lvla.crate.tables import TRAJECTORIES_SCHEMA, starts_frame
from lvla.curate.construct import CurateConfig, curate
from lvla.curate.tables import DEMOS_SCHEMA, ENTRIES_SCHEMA, GROUPS_SCHEMA, PAIRS_SCHEMA, PRETRAIN_SCHEMA
from lvla.monitor.tables import ROBUSTNESS_SCHEMA
from lvla.scenes.tables import read_warehouses
from lvla.stl.tables import BANK_SCHEMA
from lvla.tracking import Tracker

PATHS = ("trajectories", "envs", "robustness", "bank", "groups", "demos", "pairs", "pretrain", "entries", "stats")


def curate_stage(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    columns = ["traj_id", "env_id", "task_id", "n_samples", "position"]
    rollouts = starts_frame(read_table(io.trajectories, TRAJECTORIES_SCHEMA, "crate", columns=columns))
    regions = {e: w.start_box for e, w in read_warehouses(io.envs).items()}
    robustness = read_table(io.robustness, ROBUSTNESS_SCHEMA, "monitor").to_pandas()
    bank = read_table(io.bank, BANK_SCHEMA, "formulas").to_pandas()
    out = curate(rollouts, regions, robustness, bank, CurateConfig.from_params(params.curate), params.seed)
    for path, frame, schema in (
        (io.groups, out.groups, GROUPS_SCHEMA),
        (io.demos, out.demos, DEMOS_SCHEMA),
        (io.pairs, out.pairs, PAIRS_SCHEMA),
        (io.pretrain, out.pretrain, PRETRAIN_SCHEMA),
        (io.entries, out.entries, ENTRIES_SCHEMA),
    ):
        write_parquet(frame, path, schema)
    write_json(out.stats, io.stats)
    ours = out.stats["ours"]
    tracker.log_metrics({k: float(v) for k, v in ours.items() if not isinstance(v, dict)})
    tracker.log_artifact(io.stats)
    return (
        f"{ours['formula_groups']} formula-groups over {ours['distinct_formulas']} formulas and {ours['structures']} "
        f"structures; D+ {ours['satisfying_rollouts']} ({ours['satisfying_with_counterexample']} with a "
        f"counterexample), {ours['preference_pairs']} pairs; entries {ours['entries']}"
    )


if __name__ == "__main__":
    run_stage("curate", curate_stage, paths=PATHS)
