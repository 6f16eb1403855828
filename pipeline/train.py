"""Stages `train@<method>`: post-train one method of the methods table (params `train.methods`)."""

from __future__ import annotations

import hashlib
import sys
import time
from dataclasses import asdict
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np
import torch
from _common import run_stage

from lvla import config
from lvla.artifacts import read_table, write_json
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays
from lvla.curate.tables import DEMOS_SCHEMA, PAIRS_SCHEMA
from lvla.models.checkpoint import save_policy
from lvla.models.policy import policy_config
from lvla.models.processor import Processor
from lvla.scenes.tables import TASKS_SCHEMA
from lvla.seeds import derive_seed
from lvla.stl.tables import BANK_SCHEMA
from lvla.tracking import params_hash
from lvla.train.data import Demonstrations, bc_samples, fit_normalizer, load_frames, sft_samples
from lvla.train.loop import LoopSettings, train_loop
from lvla.train.methods import MethodSpec, build_policy, method_config
from lvla.train.objectives import ObjectiveSettings, flow_matching_step, ipo_step, preference_fractions, smooth_step

ART = Path("artifacts")
MODELS = ART / "models"


def _demonstrations(params: config.Params, chunk: int) -> Demonstrations:
    table = read_table(ART / "crate/trajectories.parquet", TRAJECTORIES_SCHEMA, "crate")
    ids = table.column("traj_id").to_pylist()
    tasks = {(t["env_id"], t["task_id"]): t["instruction"]
             for t in read_table(ART / "scenes/tasks.parquet", TASKS_SCHEMA, "scenes").to_pylist()}  # fmt: skip
    keys = zip(table.column("env_id").to_pylist(), table.column("task_id").to_pylist(), strict=True)
    bank = read_table(ART / "formulas/bank.parquet", BANK_SCHEMA, "formulas").to_pandas()
    index, ego, room, states = load_frames(ART / "render", params.render.resolution)
    return Demonstrations(dict(zip(ids, column_arrays(table, "position"), strict=True)),
                          {i: tasks[k] for i, k in zip(ids, keys, strict=True)}, index, ego, room, states,
                          dict(zip(bank.formula_id, bank.text, strict=True)), chunk,
                          params.monitor.episode_steps)  # fmt: skip


def _pairs(params: config.Params) -> tuple[np.ndarray, np.ndarray]:
    """(train pairs, held-out pairs) as (pos, neg, formula) rows; held out by a seeded draw per pair id."""
    pairs = read_table(ART / "curate/pairs.parquet", PAIRS_SCHEMA, "curate").to_pandas()
    rows = pairs[["pos_traj_id", "neg_traj_id", "formula_id"]].to_numpy()
    draw = np.array([derive_seed(params.seed, "train", "held_out_pair", p) / 2**64 for p in pairs.pair_id])
    held = draw < params.train.common.validation_pairs
    return rows[~held], rows[held]


def _fingerprint(params: config.Params, method: str) -> str:
    """Params and init checkpoint bytes: a resumable state is reused only for the same inputs."""
    spec = params.train.methods[method]
    digest = hashlib.sha256(params_hash(params.model_dump(mode="json")).encode())
    init = Path(spec.init_artifact)
    if init.is_file() and init.suffix == ".pt":
        digest.update(init.read_bytes())
    return digest.hexdigest()[:16]


def train(method: str, params: config.Params, tracker: Any) -> str:
    if method not in params.train.methods:
        raise config.ParamsError(f"train.methods: no method {method!r}; known: {sorted(params.train.methods)}")
    m, common = params.train.methods[method], params.train.common
    spec = MethodSpec(method, m.objective, m.data, m.init, m.spec_input, m.spec_location, m.encoder, m.steps,
                      m.smooth_weight)  # fmt: skip
    base_cfg = policy_config(params.policy, params.encoder, params.render.resolution, len(params.stl.signals))
    cfg = method_config(spec, base_cfg)
    seed = derive_seed(params.seed, "train", method) % 2**63
    device = torch.device("cuda" if torch.cuda.is_available() else "cpu")
    demos = _demonstrations(params, cfg.chunk)
    policy, normalizer, reference = build_policy(spec, cfg, MODELS, seed)
    if normalizer is None:  # base: statistics of all demonstrations
        normalizer = fit_normalizer(demos)
    policy.to(device)
    processor = Processor(cfg, normalizer, params.stl.signals)
    o = ObjectiveSettings(common.batch_size, m.smooth_weight, common.smooth_beta, common.ipo_beta, common.ipo_margin,
                          common.ipo_delta, common.anchor_weight, common.windows, common.pairs_per_step)  # fmt: skip
    step, extra = _step_fn(spec, policy, reference, processor, demos, params, o, device)
    settings = LoopSettings(m.steps, common.lr, min(common.warmup, m.steps), common.weight_decay, common.grad_clip,
                            common.save_every, common.log_every)  # fmt: skip
    started = time.perf_counter()
    final = train_loop(policy, step, settings, tracker, seed, ART / "train_state" / f"{method}.pt",
                       _fingerprint(params, method), f"train@{method}")  # fmt: skip
    metrics = {**final, "wall_time_s": time.perf_counter() - started, "steps": m.steps, **extra.get("before", {})}
    if reference is not None:
        # The same draws as the "before" check, so before/after differ only by the trained weights.
        after = preference_fractions(policy, reference, processor, demos, extra["held_out"], o, extra["check_seed"],
                                     device)  # fmt: skip
        metrics |= {f"held_out_{k}_after": v for k, v in after.items()}
    save_policy(MODELS / f"{method}.pt", policy.cpu(), normalizer, extra={"method": asdict(spec)})
    write_json(metrics, Path("reports/metrics/train") / f"{method}.json")
    tracker.log_artifact(MODELS / f"{method}.pt")
    tracker.log_dict(metrics, "final_metrics.json")
    return f"{m.steps} steps in {metrics['wall_time_s']:.0f} s, final loss {final.get('loss', float('nan')):.4f}"


def _step_fn(spec, policy, reference, processor, demos, params, o, device):  # noqa: ANN001, ANN202
    """The step function of the method's objective, and what to report besides the losses."""
    if spec.objective == "ipo":
        pairs, held = _pairs(params)
        if len(pairs) == 0:
            raise config.ParamsError("train: no training pairs; lower train.common.validation_pairs")
        seed = derive_seed(params.seed, "train", "held_out_check")
        before = preference_fractions(policy, reference, processor, demos, held, o, seed, device)
        extra = {"held_out": held, "check_seed": seed, "before": {f"held_out_{k}_before": v for k, v in before.items()}}
        return partial(ipo_step, policy, reference, processor, demos, pairs, o, device=device), extra
    if spec.data == "demonstrations":
        samples = bc_samples(demos)
    else:
        rows = read_table(ART / "curate/demos.parquet", DEMOS_SCHEMA, "curate").to_pylist()
        samples = sft_samples([(r["traj_id"], r["formula_id"], r["window_starts"]) for r in rows], demos)
    fn = smooth_step if spec.objective == "smooth" else flow_matching_step
    return partial(fn, policy, processor, demos, samples, o, device=device), {}


if __name__ == "__main__":
    name = sys.argv[1] if len(sys.argv) > 1 else ""
    run_stage(f"train@{name}", ("seed", "policy", "encoder", "train"), partial(train, name))
