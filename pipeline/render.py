"""Stage `render`: egocentric and room-view frames of every CRATE trajectory at its decision points."""

from __future__ import annotations

from types import SimpleNamespace

from _common import fan_out_options, run_stage

from lvla import config
from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays
from lvla.parallel import fan_out
from lvla.scenes.mjcf import read_mjcf
from lvla.sim.frames import Shard, render_shard
from lvla.sim.tables import shard_path, shard_paths
from lvla.tracking import Tracker


def render(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    cfg = params.render
    table = read_table(io.trajectories, TRAJECTORIES_SCHEMA, "crate")
    ids, envs = table.column("traj_id").to_pylist(), table.column("env_id").to_pylist()
    positions, velocities = column_arrays(table, "position"), column_arrays(table, "velocity")
    models = {env: read_mjcf(io.mjcf, env) for env in sorted(set(envs))}
    for stale in shard_paths(io.frames):  # a previous run may have had more shards
        stale.unlink()
    shards, out = [], io.frames.resolve()  # absolute: a Dask worker writes the shard from its own working directory
    for index, first in enumerate(range(0, len(ids), cfg.shard_size)):
        part = slice(first, first + cfg.shard_size)
        used = set(envs[part])
        shards.append(Shard(index, shard_path(out, index), tuple(ids[part]), tuple(envs[part]), tuple(positions[part]),
                            tuple(velocities[part]), {e: models[e] for e in used}, cfg.resolution, cfg.stride,
                            params.sim.heading_smoothing))  # fmt: skip
    rows = sum(fan_out(render_shard, shards, desc="render", **fan_out_options(params)))
    tracker.log_metrics({"frames": rows, "shards": len(shards), "trajectories": len(ids)})
    every = f"{cfg.resolution} px, both cameras, every {cfg.stride} steps"
    return f"{rows:,} frames ({every}) of {len(ids)} trajectories in {len(shards)} shards"


if __name__ == "__main__":
    run_stage("render", render, paths=("trajectories", "mjcf", "frames"))
