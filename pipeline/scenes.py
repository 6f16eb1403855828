"""Stage `scenes`: randomized warehouses, their six NL tasks, and one MuJoCo model per warehouse."""

from __future__ import annotations

from types import SimpleNamespace

from _common import run_stage

from lvla import config
from lvla.artifacts import atomic_path, write_parquet
from lvla.errors import ParamsError
from lvla.scenes.mjcf import mjcf_path
from lvla.scenes.model import SceneConfig
from lvla.scenes.tables import ENVS_SCHEMA, TASKS_SCHEMA, envs_table, tasks_table
from lvla.scenes.tasks import make_tasks
from lvla.scenes.warehouse import generate_warehouse
from lvla.seeds import rng_for
from lvla.sim.model import complete_mjcf
from lvla.tracking import Tracker


def scenes(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    spec = SceneConfig.from_params(params.scenes)
    try:
        warehouses = [
            generate_warehouse(i, spec, rng_for(params.seed, "scenes", i)) for i in range(params.scenes.n_envs)
        ]
    except ValueError as err:  # the generator names the scenes fields to relax
        raise ParamsError(f"scenes: {err}") from None
    tasks = [t for w in warehouses for t in make_tasks(w, rng_for(params.seed, "scenes", "tasks", w.env_id))]
    write_parquet(envs_table(warehouses), io.envs, ENVS_SCHEMA)
    write_parquet(tasks_table(tasks), io.tasks, TASKS_SCHEMA)
    for stale in io.mjcf.glob("env_*.xml"):  # a previous run may have had more warehouses
        stale.unlink()
    for w in warehouses:
        with atomic_path(mjcf_path(io.mjcf, w.env_id)) as tmp:
            tmp.write_text(complete_mjcf(w))  # the warehouse with the drone and both cameras
    obstacles = sum(len(w.obstacles) for w in warehouses) / len(warehouses)
    targets = sum(len(w.targets) for w in warehouses) / len(warehouses)
    tracker.log_metrics(
        {"envs": len(warehouses), "tasks": len(tasks), "obstacles_per_env": obstacles, "targets_per_env": targets}
    )
    tracker.log_artifact(io.tasks)
    return f"{len(warehouses)} warehouses ({obstacles:.1f} obstacles, {targets:.1f} targets each), {len(tasks)} tasks"


if __name__ == "__main__":
    run_stage("scenes", scenes, paths=("envs", "tasks", "mjcf"))
