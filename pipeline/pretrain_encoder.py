"""Stage `pretrain_encoder`: pre-train the STL encoder E_STL on the robust semantics of S_pre."""

from __future__ import annotations

import math
from types import SimpleNamespace

from _common import run_stage

from lvla import config
from lvla.artifacts import write_json
from lvla.models.encoder_checkpoint import save_encoder
from lvla.models.stl_encoder import EncoderConfig
from lvla.tracking import Tracker
from lvla.train.pretrain import PARTS, PretrainConfig, pretrain_encoder
from lvla.train.pretrain_data import finite, read_pretrain_inputs


def pretrain_stage(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    encoder_cfg = EncoderConfig.from_params(params.encoder.architecture, len(params.stl.signals))
    train_cfg = PretrainConfig.from_params(params.encoder.pretrain, params.seed)
    pairs, texts, signals = read_pretrain_inputs(io.pretrain, io.bank, io.trajectories, params.monitor.episode_steps)
    counts = pairs["part"].value_counts().to_dict()
    tracker.log_metrics({f"pairs_{part}": float(counts.get(part, 0)) for part in PARTS})
    encoder, history = pretrain_encoder(encoder_cfg, train_cfg, params.stl.signals, texts, signals, pairs, tracker)
    save_encoder(encoder, encoder_cfg, params.stl.signals, io.encoder)
    final = {k: v for k, v in history[-1].items() if k != "epoch"}
    write_json(
        {**finite(final), "epochs": train_cfg.epochs, "initial_train_loss": history[0]["train_loss"]}, io.metrics
    )
    tracker.log_dict({"history": [finite(h) for h in history]}, "pretrain_history.json")
    tracker.log_artifact(io.encoder)
    tracker.log_artifact(io.metrics)

    def show(part: str) -> str:
        acc, rho = final.get(f"{part}_sign_accuracy", math.nan), final.get(f"{part}_spearman", math.nan)
        return f"{part} sign accuracy {acc:.1%}, Spearman {rho:.3f}"

    return (
        f"E_STL pre-trained on {counts.get('train', 0):,} pairs over {len(texts)} formulas for {train_cfg.epochs} "
        f"epochs: train loss {history[0]['train_loss']:.4f} -> {final['train_loss']:.4f}; "
        f"{show('validation')}; {show('unseen_parameter')}"
    )


if __name__ == "__main__":
    run_stage("pretrain_encoder", pretrain_stage, paths=("pretrain", "bank", "trajectories", "encoder", "metrics"))
