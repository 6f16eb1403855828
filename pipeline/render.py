"""Stage `render`: egocentric and room-view frames of every CRATE trajectory at its decision points."""

from __future__ import annotations

from types import SimpleNamespace

from _common import fan_out_options, run_stage

from lvla import config
from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays
from lvla.parallel import fan_out
from lvla.scenes.mjcf import read_mjcf
from lvla.sim.frames import RenderConfig, make_shards, render_shard
from lvla.sim.tables import shard_paths
from lvla.tracking import Tracker


def render(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    cfg = RenderConfig.from_params(params)
    table = read_table(io.trajectories, TRAJECTORIES_SCHEMA, "crate")
    ids, envs = table.column("traj_id").to_pylist(), table.column("env_id").to_pylist()
    models = {env: read_mjcf(io.mjcf, env) for env in sorted(set(envs))}
    for stale in shard_paths(io.frames):  # a previous run may have had more shards
        stale.unlink()
    # Absolute: a Dask worker writes the shard from its own working directory.
    shards = make_shards(io.frames.resolve(), ids, envs, column_arrays(table, "position"), models, cfg)
    rows = sum(fan_out(render_shard, shards, desc="render", **fan_out_options(params)))
    tracker.log_metrics({"frames": rows, "shards": len(shards), "trajectories": len(ids)})
    every = (
        f"{cfg.resolution} px, both cameras, every {cfg.stride} steps of a flight and {cfg.hover_stride} of its hover"
    )
    return f"{rows:,} frames ({every}) of {len(ids)} trajectories in {len(shards)} shards"


if __name__ == "__main__":
    run_stage("render", render, paths=("trajectories", "mjcf", "frames"))
