"""The pre-trained STL encoder's checkpoint: weights, its config and the signal vocabulary (``weights_only``)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, fields
from pathlib import Path

from lvla.artifacts import load_checkpoint, save_checkpoint
from lvla.errors import CheckpointMismatch
from lvla.models.stl_encoder import EncoderConfig, STLEncoder

STAGE = "pretrain_encoder"  # the stage that writes it, named by a load error


def save_encoder(encoder: STLEncoder, cfg: EncoderConfig, signals: Sequence[str], path: Path | str) -> Path:
    """Write {"weights": state_dict, "config": asdict(cfg), "signals": [...]} atomically to ``path``."""
    if len(signals) != cfg.n_signals:
        raise ValueError(f"config has n_signals={cfg.n_signals} but signals are {list(signals)}")
    weights = {k: v.detach().cpu().clone() for k, v in encoder.state_dict().items()}
    return save_checkpoint({"weights": weights, "config": asdict(cfg), "signals": list(signals)}, path)


def load_encoder(
    path: Path | str, expected_cfg: EncoderConfig | None = None, expected_signals: Sequence[str] | None = None
) -> STLEncoder:
    """Rebuild the encoder of a :func:`save_encoder` checkpoint (loaded with weights_only=True).

    With ``expected_cfg`` (the current params) or ``expected_signals``, a checkpoint written with
    other values raises :class:`CheckpointMismatch` naming each differing key.
    """
    state = load_checkpoint(path, STAGE)
    saved = dict(state["config"])
    names = {f.name for f in fields(EncoderConfig)}
    if set(saved) != names:
        raise CheckpointMismatch(
            f"{path}: checkpoint config keys {sorted(saved)} are not EncoderConfig's "
            f"{sorted(names)}; rerun `dvc repro {STAGE}`"
        )
    if expected_cfg is not None:
        wanted = asdict(expected_cfg)
        diff = [f"{k} (checkpoint {saved[k]}, params {wanted[k]})" for k in sorted(names) if saved[k] != wanted[k]]
        if diff:
            raise CheckpointMismatch(
                f"{path}: checkpoint config differs from the params in: {', '.join(diff)}; it was written with "
                f"other encoder params: rerun `dvc repro {STAGE}`"
            )
    if expected_signals is not None and list(expected_signals) != list(state["signals"]):
        raise CheckpointMismatch(
            f"{path}: checkpoint signals differ from the params: checkpoint {list(state['signals'])}, "
            f"params {list(expected_signals)}; rerun `dvc repro {STAGE}`"
        )
    encoder = STLEncoder(EncoderConfig(**saved))
    encoder.load_state_dict(state["weights"])
    return encoder
