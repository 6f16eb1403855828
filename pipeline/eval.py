"""Stages `eval@<method>`: closed-loop rollouts of one trained policy on every evaluation entry."""

from __future__ import annotations

from types import SimpleNamespace

from _common import fan_out_options, run_stage

from lvla import config
from lvla.artifacts import write_json, write_parquet
from lvla.errors import ArtifactError, ParamsError
from lvla.evaluate.entries import read_entries
from lvla.evaluate.jobs import WarehouseJob, run_job
from lvla.evaluate.metrics import summarize, summary_seed
from lvla.evaluate.rollout import EvalConfig
from lvla.evaluate.tables import ROLLOUTS_SCHEMA, rollouts_table
from lvla.models.checkpoint import load_policy
from lvla.parallel import fan_out
from lvla.scenes.mjcf import read_mjcf
from lvla.scenes.tables import read_scenes
from lvla.tracking import Tracker

PATHS = ("checkpoint", "entries", "envs", "tasks", "mjcf", "bank", "rollouts", "summary")


def evaluate(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    if io.key not in params.train.methods:
        raise ParamsError(f"train.methods: no method {io.key!r} to evaluate; known: {sorted(params.train.methods)}")
    stage = f"train@{io.key}"
    policy, _, _ = load_policy(io.checkpoint, stage)  # a missing or damaged checkpoint fails here, before any rollout
    if policy.cfg.resolution != params.render.resolution:
        raise ArtifactError(f"{io.checkpoint} was trained at {policy.cfg.resolution} px but render.resolution is "
                            f"{params.render.resolution}; rerun `dvc repro {stage}`")  # fmt: skip
    s, signals = EvalConfig.from_params(params), tuple(params.stl.signals)
    scenes = read_scenes(io.envs, io.tasks)
    entries = read_entries(io.entries, scenes, io.bank)
    # The checkpoint path is absolute: a Dask worker loads it from its own working directory.
    jobs = [WarehouseJob(str(io.checkpoint.resolve()), stage, read_mjcf(io.mjcf, env), scenes.warehouses[env],
                         tuple(entries[env]), s, signals) for env in sorted(entries)]  # fmt: skip
    records = [r for part in fan_out(run_job, jobs, desc=f"eval@{io.key}", **fan_out_options(params)) for r in part]
    table = rollouts_table(records)
    write_parquet(table, io.rollouts, ROLLOUTS_SCHEMA)
    e = params.eval
    summary = summarize(table.to_pandas(), summary_seed(params.seed), e.bootstrap_resamples, e.confidence)
    write_json(summary, io.summary)
    tracker.log_metrics({f"{split}/{k}": v for split, m in summary.items() for k, v in m.items()
                         if isinstance(v, (int, float))})  # fmt: skip
    tracker.log_dict(summary, "eval_metrics.json")
    sat = ", ".join(f"{split} {m['stl_sat']:.1f}%" for split, m in summary.items())
    return f"{len(records)} rollouts over {len(jobs)} warehouses; STL sat {sat}"


if __name__ == "__main__":
    run_stage("eval", evaluate, paths=PATHS, keyed=True)
