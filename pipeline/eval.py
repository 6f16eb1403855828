"""Stages `eval@<method>`: closed-loop rollouts of one trained policy on every evaluation entry."""

from __future__ import annotations

import sys
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
from _common import fan_out_options, run_stage

from lvla import config
from lvla.artifacts import ArtifactError, read_table, write_json, write_parquet
from lvla.curate.tables import ENTRIES_SCHEMA
from lvla.evaluate.jobs import WarehouseJob, run_job
from lvla.evaluate.metrics import summarize
from lvla.evaluate.rollout import Entry, EvalSettings
from lvla.evaluate.tables import ROLLOUTS_SCHEMA, rollouts_table
from lvla.models.checkpoint import load_policy
from lvla.parallel import fan_out
from lvla.scenes.tables import ENVS_SCHEMA, TASKS_SCHEMA, tasks_from_table, warehouses_from_table
from lvla.seeds import derive_seed
from lvla.sim.simulator import SimSettings
from lvla.stl.tables import BANK_SCHEMA

ART = Path("artifacts")


def _entries(params: config.Params) -> dict[int, list[Entry]]:
    """The evaluation entries per warehouse, with their target boxes, formula text and per-start seeds."""
    rows = read_table(ART / "curate/eval_entries.parquet", ENTRIES_SCHEMA, "curate").to_pylist()
    warehouses = {w.env_id: w for w in warehouses_from_table(read_table(ART / "scenes/envs.parquet", ENVS_SCHEMA,
                                                                        "scenes"))}  # fmt: skip
    tasks = {(t.env_id, t.task_id): t for t in tasks_from_table(read_table(ART / "scenes/tasks.parquet", TASKS_SCHEMA,
                                                                          "scenes"))}  # fmt: skip
    bank = read_table(ART / "formulas/bank.parquet", BANK_SCHEMA, "formulas").to_pandas()
    texts = dict(zip(bank.formula_id, bank.text, strict=True))
    per_env: dict[int, list[Entry]] = {}
    for row in rows:
        task, warehouse = tasks[(row["env_id"], row["task_id"])], warehouses[row["env_id"]]
        targets = np.array([[warehouse.targets[i].lo, warehouse.targets[i].hi] for i in task.target_ids])
        starts = np.asarray(row["initial_states"], dtype=float)
        # Seeds depend on the entry and the start only: every method meets the same noise (paired comparisons).
        seeds = tuple(derive_seed(row["seed"], "eval", i) for i in range(len(starts)))
        entry = Entry(row["entry_id"], row["split"], row["task_id"], texts[row["formula_id"]], task.instruction,
                      targets, starts, seeds)  # fmt: skip
        per_env.setdefault(row["env_id"], []).append(entry)
    return per_env


def _mjcf(env_id: int) -> str:
    path = ART / "scenes/mjcf" / f"env_{env_id:02d}.xml"
    if not path.is_file():
        raise ArtifactError(f"missing artifact {path}: it is written by stage 'scenes'; run `dvc repro scenes`")
    return path.read_text()


def settings(params: config.Params) -> EvalSettings:
    """Episodes of ``monitor.episode_steps`` samples, the simulator of ``sim`` at ``rate_hz``."""
    sim = SimSettings(rate_hz=params.rate_hz, **params.sim.model_dump())
    return EvalSettings(params.monitor.episode_steps - 1, params.eval.actions_per_query, params.render.resolution, sim)


def evaluate(method: str, params: config.Params, tracker: Any) -> str:
    if method not in params.train.methods:
        raise config.ParamsError(
            f"train.methods: no method {method!r} to evaluate; known: {sorted(params.train.methods)}"
        )
    checkpoint, stage = ART / "models" / f"{method}.pt", f"train@{method}"
    policy, _, _ = load_policy(checkpoint, stage)  # a missing or damaged checkpoint fails here, before any rollout
    if policy.cfg.resolution != params.render.resolution:
        raise ArtifactError(f"{checkpoint} was trained at {policy.cfg.resolution} px but render.resolution is "
                            f"{params.render.resolution}; rerun `dvc repro {stage}`")  # fmt: skip
    s, signals = settings(params), tuple(params.stl.signals)
    # The checkpoint path is absolute: a Dask worker loads it from its own working directory.
    jobs = [WarehouseJob(str(checkpoint.resolve()), stage, _mjcf(env), tuple(entries), s, signals)
            for env, entries in sorted(_entries(params).items())]  # fmt: skip
    records = [r for part in fan_out(run_job, jobs, desc=f"eval@{method}", **fan_out_options(params)) for r in part]
    table = rollouts_table(records)
    write_parquet(table, ART / "eval" / method / "rollouts.parquet", ROLLOUTS_SCHEMA)
    e = params.eval
    summary = summarize(table.to_pandas(), derive_seed(params.seed, "eval", "bootstrap") % 2**32,
                        e.bootstrap_resamples, e.confidence)  # fmt: skip
    write_json(summary, Path("reports/metrics") / f"{method}.json")
    tracker.log_metrics({f"{split}/{k}": v for split, m in summary.items() for k, v in m.items()
                         if isinstance(v, (int, float))})  # fmt: skip
    tracker.log_dict(summary, "eval_metrics.json")
    sat = ", ".join(f"{split} {m['stl_sat']:.1f}%" for split, m in summary.items())
    return f"{len(records)} rollouts over {len(jobs)} warehouses; STL sat {sat}"


if __name__ == "__main__":
    name = sys.argv[1] if len(sys.argv) > 1 else ""
    run_stage(f"eval@{name}", ("seed", "rate_hz", "sim", "render", "monitor", "stl", "eval"), partial(evaluate, name))
