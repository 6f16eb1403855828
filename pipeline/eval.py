"""Stages `eval@<method>`: closed-loop rollouts of one trained policy on every evaluation entry, and the same
rollouts with each entry's formula swapped for another of its split (lvla.evaluate.counterfactual)."""

from __future__ import annotations

from types import SimpleNamespace

from _common import fan_out_options, run_stage

from lvla import config
from lvla.artifacts import write_json, write_parquet
from lvla.errors import ArtifactError, ParamsError
from lvla.evaluate.counterfactual import reads_formula, swapped_count, swapped_entries
from lvla.evaluate.entries import read_entries
from lvla.evaluate.jobs import WarehouseJob, run_job
from lvla.evaluate.metrics import conditioning, summarize, summary_seed
from lvla.evaluate.rollout import EvalConfig
from lvla.evaluate.tables import ROLLOUTS_SCHEMA, rollouts_table
from lvla.models.checkpoint import load_policy
from lvla.parallel import fan_out
from lvla.scenes.mjcf import read_mjcf
from lvla.scenes.tables import read_scenes
from lvla.tracking import Tracker

PATHS = ("checkpoint", "entries", "envs", "tasks", "mjcf", "bank", "rollouts", "swapped", "summary")


def evaluate(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    if io.key not in params.train.methods:
        raise ParamsError(f"train.methods: no method {io.key!r} to evaluate; known: {sorted(params.train.methods)}")
    stage = f"train@{io.key}"
    policy, _, _ = load_policy(io.checkpoint, stage)  # a missing or damaged checkpoint fails here, before any rollout
    if policy.cfg.resolution != params.render.resolution:
        raise ArtifactError(
            f"{io.checkpoint} was trained at {policy.cfg.resolution} px but render.resolution is "
            f"{params.render.resolution}; rerun `dvc repro {stage}`"
        )
    s, signals = EvalConfig.from_params(params), tuple(params.stl.signals)
    scenes = read_scenes(io.envs, io.tasks)
    entries = read_entries(io.entries, scenes, io.bank)
    swapped = swapped_entries(entries, params.seed)
    reads = reads_formula(policy.cfg.spec_input)  # an STL-blind policy's swapped rollouts are its own
    groups = (entries, swapped) if reads else (entries,)
    # The checkpoint path is absolute: a Dask worker loads it from its own working directory.
    jobs = [
        WarehouseJob(
            str(io.checkpoint.resolve()),
            stage,
            read_mjcf(io.mjcf, env),
            scenes.warehouses[env],
            tuple(group[env]),
            s,
            signals,
        )
        for group in groups
        for env in sorted(group)
    ]
    parts = fan_out(run_job, jobs, desc=f"eval@{io.key}", **fan_out_options(params))
    own = [r for part in parts[: len(entries)] for r in part]
    other = [r for part in parts[len(entries) :] for r in part] if reads else own
    table, other_table = rollouts_table(own), rollouts_table(other)
    write_parquet(table, io.rollouts, ROLLOUTS_SCHEMA)
    write_parquet(other_table, io.swapped, ROLLOUTS_SCHEMA)
    e, seed = params.eval, summary_seed(params.seed)
    own_frame, other_frame = table.to_pandas(), other_table.to_pandas()
    summary = summarize(own_frame, seed, e.bootstrap_resamples, e.confidence)
    counts = swapped_count(swapped)
    for split, c in conditioning(own_frame, other_frame, seed, e.bootstrap_resamples, e.confidence).items():
        summary[split] |= {
            "swapped_stl_sat": c["swapped_stl_sat"],
            "swapped_stl_sat_ci": c["swapped_stl_sat_ci"],
            "conditioning_gap": c["gap"],
            "swapped_entries": counts.get(split, 0),
        }
    write_json(summary, io.summary)
    tracker.log_metrics(
        {f"{split}/{k}": v for split, m in summary.items() for k, v in m.items() if isinstance(v, (int, float))}
        | {f"{split}/conditioning_gap": m["conditioning_gap"]["difference"] for split, m in summary.items()}
    )
    tracker.log_dict(summary, "eval_metrics.json")
    sat = ", ".join(f"{split} {m['stl_sat']:.1f}%" for split, m in summary.items())
    gap = ", ".join(f"{split} {m['conditioning_gap']['difference']:+.1f}" for split, m in summary.items())
    twin = "and as many with swapped formulas" if reads else "STL-blind: the swapped ones are the same"
    return f"{len(own)} rollouts ({twin}) over {len(entries)} warehouses; STL sat {sat}; true − swapped φ {gap} points"


if __name__ == "__main__":
    run_stage("eval", evaluate, paths=PATHS, keyed=True)
