"""Stage `pretrain_encoder`: pre-train the STL encoder E_STL on the robust semantics of S_pre."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from _common import run_stage

from lvla import config
from lvla.artifacts import ArtifactError, read_table, write_json
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays
from lvla.curate.tables import PRETRAIN_SCHEMA
from lvla.models.encoder_checkpoint import save_encoder
from lvla.models.stl_encoder import EncoderConfig
from lvla.monitor.episodes import episode_signals
from lvla.stl.tables import BANK_SCHEMA
from lvla.train.pretrain import PretrainConfig, pretrain_encoder

PRETRAIN = Path("artifacts/curate/pretrain.parquet")
BANK = Path("artifacts/formulas/bank.parquet")
TRAJECTORIES = Path("artifacts/crate/trajectories.parquet")
OUT = Path("artifacts/models")
CHECKPOINT = OUT / "stl_encoder.pt"
METRICS = Path("reports/metrics/pretrain_encoder.json")  # small, in git: DVC metrics


def configs(params: config.Params) -> tuple[EncoderConfig, PretrainConfig]:
    """The encoder and pre-training settings of ``params.encoder`` (plus the global seed and vocabulary)."""
    e = params.encoder
    encoder = EncoderConfig(n_signals=len(params.stl.signals), width=e.width, layers=e.layers, out_dim=e.out_dim,
                            time_scale=e.time_scale, threshold_scale=e.threshold_scale)  # fmt: skip
    train = PretrainConfig(epochs=e.epochs, batch_size=e.batch_size, lr=e.lr, weight_decay=e.weight_decay,
                           huber_delta=e.huber_delta, rho_scale=e.rho_scale, seed=params.seed,
                           traj_width=e.traj_width, head_width=e.head_width)  # fmt: skip
    return encoder, train


def load_inputs(steps: int) -> tuple[pd.DataFrame, dict[int, str], np.ndarray]:
    """S_pre with a ``traj_index`` column, the referenced formula texts, and the (N, steps, 3) episodes."""
    pairs = read_table(PRETRAIN, PRETRAIN_SCHEMA, "curate").to_pandas()
    bank = read_table(BANK, BANK_SCHEMA, "formulas", columns=["formula_id", "text"]).to_pandas()
    texts = dict(zip(bank["formula_id"].astype(int), bank["text"], strict=True))
    missing = sorted(set(pairs["formula_id"].astype(int)) - set(texts))
    if missing:
        raise ArtifactError(f"{PRETRAIN} references formulas missing from {BANK}: {missing[:10]}; rerun curate")
    table = read_table(TRAJECTORIES, TRAJECTORIES_SCHEMA, "crate", columns=["traj_id", "position"])
    lookup = {int(t): row for row, t in enumerate(table.column("traj_id").to_numpy())}
    wanted = np.unique(pairs["traj_id"].to_numpy())  # sorted: traj_index below is a searchsorted position
    absent = [int(t) for t in wanted if int(t) not in lookup]
    if absent:
        raise ArtifactError(f"{PRETRAIN} trajectories missing from {TRAJECTORIES}: {absent[:10]}; rerun curate")
    rows = np.array([lookup[int(t)] for t in wanted], dtype=np.int64)
    positions = column_arrays(table.take(rows), "position")
    signals = episode_signals(positions, steps)  # the episodes ρ was computed on (stage monitor)
    pairs = pairs.assign(traj_index=np.searchsorted(wanted, pairs["traj_id"].to_numpy()))
    return pairs, {f: texts[f] for f in sorted(set(pairs["formula_id"].astype(int)))}, signals


def _finite(metrics: dict[str, float]) -> dict[str, float | None]:
    """JSON-safe metrics: NaN or infinite values (e.g. an undefined Spearman) become null."""
    return {k: (float(v) if math.isfinite(v) else None) for k, v in metrics.items()}


def pretrain_stage(params: config.Params, tracker: Any) -> str:
    encoder_cfg, train_cfg = configs(params)
    pairs, texts, signals = load_inputs(params.monitor.episode_steps)
    counts = pairs["part"].value_counts().to_dict()
    tracker.log_metrics({f"pairs_{part}": float(counts.get(part, 0)) for part in ("train", "validation",
                                                                                  "unseen_parameter")})  # fmt: skip
    encoder, history = pretrain_encoder(encoder_cfg, train_cfg, params.stl.signals, texts, signals, pairs, tracker)
    save_encoder(encoder, encoder_cfg, params.stl.signals, CHECKPOINT)
    final = {k: v for k, v in history[-1].items() if k != "epoch"}
    write_json({**_finite(final), "epochs": train_cfg.epochs, "initial_train_loss": history[0]["train_loss"]}, METRICS)
    tracker.log_dict({"history": [_finite(h) for h in history]}, "pretrain_history.json")
    tracker.log_artifact(CHECKPOINT)
    tracker.log_artifact(METRICS)

    def show(part: str) -> str:
        acc, rho = final.get(f"{part}_sign_accuracy", math.nan), final.get(f"{part}_spearman", math.nan)
        return f"{part} sign accuracy {acc:.1%}, Spearman {rho:.3f}"

    return (
        f"E_STL pre-trained on {counts.get('train', 0):,} pairs over {len(texts)} formulas for {train_cfg.epochs} "
        f"epochs: train loss {history[0]['train_loss']:.4f} -> {final['train_loss']:.4f}; "
        f"{show('validation')}; {show('unseen_parameter')}"
    )


if __name__ == "__main__":
    run_stage("pretrain_encoder", ("seed", "stl", "encoder"), pretrain_stage)
