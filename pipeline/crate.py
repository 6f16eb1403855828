"""Stage `crate`: certified demonstrations for every (warehouse, task) with CRATE."""

from __future__ import annotations

from types import SimpleNamespace

from _common import fan_out_options, run_stage

from lvla import config
from lvla.artifacts import write_json, write_parquet
from lvla.crate.generate import COUNT_KEYS, generate, instance_for
from lvla.crate.plan import CrateConfig
from lvla.crate.tables import TRAJECTORIES_SCHEMA, trajectories_table
from lvla.errors import ParamsError
from lvla.scenes.tables import read_scenes
from lvla.tracking import Tracker


def crate(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    scenes = read_scenes(io.envs, io.tasks)
    instances = [instance_for(scenes.warehouses[t.env_id], t) for t in scenes.tasks.values()]
    trajectories, per_task = generate(
        instances, CrateConfig.from_params(params.crate, params.rate_hz), params.seed, **fan_out_options(params)
    )
    totals = {k: sum(row[k] for row in per_task) for k in COUNT_KEYS}
    if not trajectories:
        raise ParamsError(
            f"crate: no trajectory survived ({totals}); relax crate.duration_range / crate.v_max / crate.a_max "
            "(infeasible QPs) or crate.clearance / crate.margin (no corridor)"
        )
    empty = [(r["env_id"], r["task_id"]) for r in per_task if r["trajectories_kept"] == 0]
    write_parquet(trajectories_table(trajectories), io.trajectories, TRAJECTORIES_SCHEMA)
    write_json({"totals": totals, "instances_without_trajectories": empty, "per_task": per_task}, io.summary)
    tracker.log_metrics({k: float(v) for k, v in totals.items()} | {"instances_empty": len(empty)})
    tracker.log_artifact(io.summary)
    return (
        f"{len(trajectories)} certified trajectories over {len(instances)} instances "
        f"({totals['routes_found']} routes, {totals['corridors_discarded']} corridors discarded, "
        f"{totals['qp_infeasible']} infeasible and {totals['qp_inaccurate']} inaccurate of {totals['qp_draws']} QPs)"
    )


if __name__ == "__main__":
    run_stage("crate", crate, paths=("envs", "tasks", "trajectories", "summary"))
