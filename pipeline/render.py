"""Stage `render`: egocentric and room-view frames of every CRATE trajectory at its decision points."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from _common import fan_out_options, run_stage

from lvla import config
from lvla.artifacts import ArtifactError, read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays
from lvla.parallel import fan_out
from lvla.sim.frames import Shard, render_shard

OUT = Path("artifacts/render")
MJCF = Path("artifacts/scenes/mjcf")


def _models(env_ids: set[int]) -> dict[int, str]:
    models = {}
    for env in sorted(env_ids):
        path = MJCF / f"env_{env:02d}.xml"
        if not path.is_file():
            raise ArtifactError(f"missing artifact {path}: it is written by stage 'scenes'; run `dvc repro scenes`")
        models[env] = path.read_text()
    return models


def render(params: config.Params, tracker: Any) -> str:
    cfg = params.render
    table = read_table(Path("artifacts/crate/trajectories.parquet"), TRAJECTORIES_SCHEMA, "crate")
    ids, envs = table.column("traj_id").to_pylist(), table.column("env_id").to_pylist()
    positions, velocities = column_arrays(table, "position"), column_arrays(table, "velocity")
    models = _models(set(envs))
    for stale in OUT.glob("frames-*.parquet"):  # a previous run may have had more shards
        stale.unlink()
    shards, out = [], OUT.resolve()  # absolute: a Dask worker writes the shard from its own working directory
    for index, first in enumerate(range(0, len(ids), cfg.shard_size)):
        part = slice(first, first + cfg.shard_size)
        used = set(envs[part])
        shards.append(Shard(index, out / f"frames-{index:04d}.parquet", tuple(ids[part]), tuple(envs[part]),
                            tuple(positions[part]), tuple(velocities[part]), {e: models[e] for e in used},
                            cfg.resolution, cfg.stride, params.sim.heading_smoothing))  # fmt: skip
    rows = sum(fan_out(render_shard, shards, desc="render", **fan_out_options(params)))
    tracker.log_metrics({"frames": rows, "shards": len(shards), "trajectories": len(ids)})
    every = f"{cfg.resolution} px, both cameras, every {cfg.stride} steps"
    return f"{rows:,} frames ({every}) of {len(ids)} trajectories in {len(shards)} shards"


if __name__ == "__main__":
    run_stage("render", ("render", "sim"), render)
