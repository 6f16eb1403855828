"""Stages `train@<method>`: post-train one method of the methods table (params `train.methods`)."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from types import SimpleNamespace

import torch
from _common import loaded_sources, run_stage

from lvla import config
from lvla.artifacts import write_json
from lvla.errors import ParamsError
from lvla.models.checkpoint import save_policy, save_weights, snapshot_path, snapshot_paths
from lvla.models.policy import PolicyConfig
from lvla.models.processor import Processor
from lvla.seeds import derive_seed
from lvla.tracking import Tracker
from lvla.train.data import (
    bc_samples,
    fit_normalizer,
    formula_swaps,
    read_d_plus,
    read_demonstrations,
    split_pairs,
)
from lvla.train.history import write_history
from lvla.train.loop import LoopConfig, fingerprint, train_loop
from lvla.train.methods import MethodConfig, build_policy, method_policy_config
from lvla.train.objectives import ObjectiveConfig, preference_fractions, step_for
from lvla.train.settings import objective_settings, optimisation

PATHS = (
    "frames",
    "trajectories",
    "envs",
    "tasks",
    "bank",
    "data",
    "init",
    "stl_encoder",
    "encoder",
    "checkpoint",
    "snapshots",
    "metrics",
    "history",
    "state",
)


def _method(params: config.Params, io: SimpleNamespace) -> config.MethodParams:
    """The method's params, the files it starts from checked against its ``init`` and ``encoder``; its training
    data (``data_artifact``) is checked by the reader's schema, or must be D itself for a method trained on D."""
    if io.key not in params.train.methods:
        raise ParamsError(f"train.methods: no method {io.key!r}; known: {sorted(params.train.methods)}")
    m = params.train.methods[io.key]
    init = io.checkpoint.parent / f"{m.init}.pt" if m.init else io.trajectories
    encoder = io.encoder if m.loads_pretrained_encoder else io.trajectories
    checked = [("init_artifact", io.init, init), ("encoder_artifact", io.stl_encoder, encoder)]
    if m.data == "demonstrations":  # D⁺ and P are the curate stage's tables: their readers check the schema
        checked.append(("data_artifact", io.data, io.trajectories))
    for key, given, wanted in checked:
        if Path(given) != Path(wanted):  # the file a method starts from must be its DVC dependency, and only it
            raise ParamsError(f"train.methods.{io.key}.{key}: must be {str(wanted)!r} for this method, got {given}")
    return m


def train(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    m = _method(params, io)
    method, signals = MethodConfig.from_params(io.key, m), params.stl.signals
    base = PolicyConfig.from_params(params.policy, params.encoder.architecture, params.render.resolution, len(signals))
    cfg = method_policy_config(method, base)
    seed = derive_seed(params.seed, "train", io.key) % 2**63
    device = torch.device("cuda" if torch.cuda.is_available() else "cpu")
    demos = read_demonstrations(
        io.trajectories,
        io.envs,
        io.tasks,
        io.bank,
        io.frames,
        params.render.resolution,
        cfg.chunk,
        params.monitor.episode_steps,
    )
    init = io.init if method.init else None
    zero_spec = params.train.common.spec_projection_init == "zero"
    policy, normalizer, reference = build_policy(method, cfg, init, io.stl_encoder, seed, zero_spec)
    normalizer = normalizer or fit_normalizer(demos, cfg.use_time)  # base: the statistics of all demonstrations
    policy.to(device)
    if reference is not None:
        reference.to(device)
    processor = Processor(cfg, normalizer, signals)
    objective = ObjectiveConfig.from_params(params.train, io.key)
    metrics: dict[str, float] = {}
    if method.objective == "ipo":
        held_fraction = objective_settings(params.train.objectives.ipo, m).validation_pairs
        data, held = split_pairs(io.data, params.seed, held_fraction)
        if len(data) == 0:
            where = f"train.objectives.ipo or train.methods.{io.key}.optim"
            raise ParamsError(f"train: no training pairs; lower validation_pairs ({where})")
        check = derive_seed(params.seed, "train", "held_out_check")  # the same windows and noise before and after
        before = preference_fractions(policy, reference, processor, demos, held, objective, check, device)
        metrics |= {f"held_out_{k}_before": v for k, v in before.items()}
    else:
        data = (
            bc_samples(demos)
            if method.data == "demonstrations"
            else read_d_plus(io.data, demos, objective.shared_starts, objective.shared_weight, objective.shared_gap)
        )
    swaps = formula_swaps(method.objective, data, io.data) if objective.swaps_formulas else None
    step = step_for(method.objective, policy, reference, processor, demos, data, objective, device, swaps)
    loop = LoopConfig.from_params(optimisation(params.train.common, m), method.steps)
    resume = fingerprint(params.model_dump(mode="json"), init, loaded_sources(__file__))
    extra = {"method": asdict(method)}
    for stale in snapshot_paths(io.snapshots):  # a previous run may have kept other steps
        stale.unlink()

    def snapshot(at: int, weights: dict) -> None:
        save_weights(snapshot_path(io.snapshots, at), weights, cfg, normalizer, extra | {"step": at})

    trained = train_loop(policy, step, loop, tracker, seed, io.state, resume, f"train@{io.key}", snapshot)
    final = trained.last
    metrics |= {k: v for k, v in final.items() if k != "samples_per_s"} | {"steps": method.steps}
    if reference is not None:
        after = preference_fractions(policy, reference, processor, demos, held, objective, check, device)
        metrics |= {f"held_out_{k}_after": v for k, v in after.items()}
    save_policy(io.checkpoint, policy.cpu(), normalizer, extra=extra)
    write_json(metrics, io.metrics)  # results only: run timings are in MLflow and in `lvla timings`
    write_history(trained.history, io.history)  # the loss per logged step, for `dvc plots`
    tracker.log_artifact(io.checkpoint)
    tracker.log_dict(metrics, "final_metrics.json")
    return f"{method.steps} steps, final loss {final.get('loss', float('nan')):.4f}"


if __name__ == "__main__":
    run_stage("train", train, paths=PATHS, keyed=True)
