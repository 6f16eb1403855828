"""Stage `crate`: certified demonstrations for every (warehouse, task) with CRATE."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from _common import fan_out_options, run_stage

from lvla import config
from lvla.artifacts import read_table, write_json, write_parquet
from lvla.crate.generate import COUNT_KEYS, crate_spec, generate, instance_for
from lvla.crate.tables import TRAJECTORIES_SCHEMA, trajectories_table
from lvla.scenes.tables import ENVS_SCHEMA, TASKS_SCHEMA, tasks_from_table, warehouses_from_table

SCENES = Path("artifacts/scenes")
OUT = Path("artifacts/crate")


def crate(params: config.Params, tracker: Any) -> str:
    warehouses = {
        w.env_id: w for w in warehouses_from_table(read_table(SCENES / "envs.parquet", ENVS_SCHEMA, "scenes"))
    }
    tasks = tasks_from_table(read_table(SCENES / "tasks.parquet", TASKS_SCHEMA, "scenes"))
    instances = [instance_for(warehouses[t.env_id], t) for t in tasks]
    trajectories, per_task = generate(instances, crate_spec(params.crate, params.rate_hz), params.seed,
                                      **fan_out_options(params))  # fmt: skip
    totals = {k: sum(row[k] for row in per_task) for k in COUNT_KEYS}
    if not trajectories:
        raise config.ParamsError(
            f"crate: no trajectory survived ({totals}); relax crate.duration_range / crate.v_max / crate.a_max "
            "(infeasible QPs) or crate.clearance / crate.margin (no corridor)"
        )
    empty = [(r["env_id"], r["task_id"]) for r in per_task if r["trajectories_kept"] == 0]
    write_parquet(trajectories_table(trajectories), OUT / "trajectories.parquet", TRAJECTORIES_SCHEMA)
    write_json({"totals": totals, "instances_without_trajectories": empty, "per_task": per_task}, OUT / "summary.json")
    tracker.log_metrics({k: float(v) for k, v in totals.items()} | {"instances_empty": len(empty)})
    tracker.log_artifact(OUT / "summary.json")
    return (
        f"{len(trajectories)} certified trajectories over {len(instances)} instances "
        f"({totals['routes_found']} routes, {totals['corridors_discarded']} corridors discarded, "
        f"{totals['qp_infeasible']} infeasible and {totals['qp_inaccurate']} inaccurate of {totals['qp_draws']} QPs)"
    )


if __name__ == "__main__":
    run_stage("crate", ("seed", "rate_hz", "crate"), crate)
