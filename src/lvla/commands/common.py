"""What several `lvla` commands share: where dvc.yaml puts the artifacts they read, and the scenes stage's
warehouses rebuilt from the params (for the benchmarks, which need no artifacts)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lvla import config

# Where `dvc repro` puts the artifacts the commands read (dvc.yaml's vars; tests/test_cli.py checks them).
ARTIFACT_DEFAULTS = {
    "envs": "artifacts/scenes/envs.parquet",
    "tasks": "artifacts/scenes/tasks.parquet",
    "trajectories": "artifacts/crate/trajectories.parquet",
}


# `lvla diagnose`: the artifacts it reads besides ARTIFACT_DEFAULTS, where dvc.yaml's vars.art puts them
# (tests/diagnose/test_cli.py checks them); a checkpoint is <models>/<method>.pt, snapshots <snapshots>/<method>/.
DIAGNOSE_DEFAULTS = {
    "entries": "artifacts/curate/eval_entries.parquet",
    "bank": "artifacts/formulas/bank.parquet",
    "mjcf": "artifacts/scenes/mjcf",
    "frames": "artifacts/render",
    "demos": "artifacts/curate/demos.parquet",
    "models": "artifacts/models",
    "snapshots": "artifacts/snapshots",
    "eval": "artifacts/eval",
}
SUPERVISION_PAIRS = "artifacts/curate/pairs.parquet"
COVERAGE_ROBUSTNESS = "artifacts/monitor/robustness.parquet"


def scene_warehouses(params: config.Params) -> list:
    from lvla.scenes.model import SceneConfig
    from lvla.scenes.warehouse import generate_warehouse
    from lvla.seeds import rng_for

    spec = SceneConfig.from_params(params.scenes)
    return [generate_warehouse(e, spec, rng_for(params.seed, "scenes", e)) for e in range(params.scenes.n_envs)]


def scene_instances(params: config.Params) -> list:
    """The CRATE instances of the warehouses and tasks the scenes stage builds from ``params``."""
    from lvla.crate.generate import instance_for
    from lvla.scenes.tasks import make_tasks
    from lvla.seeds import rng_for

    out = []
    for w in scene_warehouses(params):
        out += [instance_for(w, t) for t in make_tasks(w, rng_for(params.seed, "scenes", "tasks", w.env_id))]
    return out


def positions_by_id(path: Path) -> dict[int, np.ndarray]:
    """{traj_id: (T, 3) positions} of a crate trajectories table."""
    from lvla.artifacts import read_table
    from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays

    table = read_table(path, TRAJECTORIES_SCHEMA, "crate")
    return dict(zip(table.column("traj_id").to_pylist(), column_arrays(table, "position"), strict=True))


def policy_config(params: config.Params):
    """The policy section's config, as every train stage builds it before the method's own switches."""
    from lvla.models.policy import PolicyConfig

    return PolicyConfig.from_params(
        params.policy, params.encoder.architecture, params.render.resolution, len(params.stl.signals)
    )
