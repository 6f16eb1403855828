"""Pre-training of the STL encoder on robust semantics (paper: "STL encoder pre-training").

For every pair (s⁽ⁱ⁾, φ⁽ʲ⁾) of S_pre the model predicts r̂ = g_ψ(E_STL(φ), E_traj(s)) and minimises

    L_pre = E[H_δ(r̂ − tanh(ρ / c))]

on the ``train`` rows with AdamW. Each epoch is followed by an evaluation on the ``validation`` and
``unseen_parameter`` rows (loss, sign accuracy, Spearman correlation of r̂ with ρ). Only E_STL is
returned; E_traj and g_ψ are discarded.

Determinism: parameters are initialised after ``torch.manual_seed(seed)`` and the minibatch order
comes from a numpy generator seeded by :func:`lvla.seeds.derive_seed`, so a seed gives identical
weights on the CPU. Each formula's graph is built once; a minibatch embeds each distinct formula
(and trajectory) once and gathers the rows.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
import pandas as pd
import torch
from scipy.stats import spearmanr
from torch import nn
from tqdm import tqdm

from lvla.models.stl_encoder import EncoderConfig, STLEncoder
from lvla.models.trajectory_encoder import RobustnessHead, TrajectoryEncoder
from lvla.seeds import derive_seed
from lvla.stl.graph import graph_tensors
from lvla.tracking import Tracker
from lvla.train.huber import huber

STAGE = "pretrain_encoder"
PARTS = ("train", "validation", "unseen_parameter")
EVAL_BATCH = 2048  # pairs per forward pass when evaluating


@dataclass(frozen=True)
class PretrainConfig:
    """Optimisation settings of :func:`pretrain_encoder` and the sizes of the discarded E_traj and g_ψ."""

    epochs: int
    batch_size: int
    lr: float
    weight_decay: float
    huber_delta: float  # δ of H_δ
    rho_scale: float  # c of tanh(ρ / c), metres
    seed: int
    traj_width: int  # E_traj hidden width and output dimension
    head_width: int  # g_ψ hidden width
    room_scale: float = 10.0  # E_traj divides positions by this (m): an input scale, not a param

    @classmethod
    def from_params(cls, pretrain: Any, seed: int) -> PretrainConfig:
        """From the ``encoder.pretrain`` params section and the global seed."""
        names = [f.name for f in fields(cls) if f.name not in ("seed", "room_scale")]
        return cls(seed=seed, **{n: getattr(pretrain, n) for n in names})


class FormulaGraphs:
    """Syntax graphs of a fixed list of formulas, built once; :meth:`collate` batches any subset."""

    def __init__(self, texts: Sequence[str], signals: Sequence[str]) -> None:
        graphs = [graph_tensors(text, signals) for text in texts]
        self.x = [x for x, _ in graphs]
        self.edges = [e for _, e in graphs]
        self.sizes = torch.tensor([x.shape[0] for x in self.x], dtype=torch.long)

    def collate(self, index: np.ndarray) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, int]:
        """Formulas ``index`` (k,) → x (V, D), edge_index (2, E), batch (V,), k — the inputs of STLEncoder.embed."""
        index = np.asarray(index, dtype=np.int64)
        sizes = self.sizes[torch.from_numpy(index)]
        offsets = torch.cumsum(sizes, 0) - sizes
        x = torch.cat([self.x[i] for i in index])
        edges = torch.cat([self.edges[i] + off for i, off in zip(index, offsets.tolist(), strict=True)], dim=1)
        batch = torch.repeat_interleave(torch.arange(len(index)), sizes)
        return x, edges, batch, len(index)


class _PretrainModel(nn.Module):
    """E_STL, E_traj and g_ψ together: (formula rows, trajectory rows) → r̂."""

    def __init__(self, encoder: STLEncoder, cfg: PretrainConfig, n_channels: int) -> None:
        super().__init__()
        self.encoder = encoder
        self.traj = TrajectoryEncoder(n_channels, cfg.traj_width, cfg.traj_width, room_scale=cfg.room_scale)
        self.head = RobustnessHead(encoder.cfg.out_dim, cfg.traj_width, cfg.head_width)

    def forward(
        self, graphs: FormulaGraphs, trajectories: torch.Tensor, formula_rows: np.ndarray, traj_rows: np.ndarray
    ) -> torch.Tensor:
        """formula_rows, traj_rows (B,) indices into ``graphs`` and ``trajectories`` (N, T, C) → r̂ (B,)."""
        formulas, f_inv = np.unique(formula_rows, return_inverse=True)
        trajs, t_inv = np.unique(traj_rows, return_inverse=True)
        z_stl = self.encoder.embed(*graphs.collate(formulas))[torch.from_numpy(f_inv)]
        z_traj = self.traj(trajectories[torch.from_numpy(trajs)])[torch.from_numpy(t_inv)]
        return self.head(z_stl, z_traj)


@dataclass
class _Part:
    """The rows of one part of S_pre: formula rows, trajectory rows, ρ (all (n,)) and target tanh(ρ/c)."""

    formula: np.ndarray
    traj: np.ndarray
    rho: np.ndarray
    target: torch.Tensor


def _parts(pairs: pd.DataFrame, formula_row: Mapping[int, int], n_traj: int, rho_scale: float) -> dict[str, _Part]:
    """Split S_pre by part and map formula ids to graph rows, checking every reference."""
    missing = {"traj_index", "formula_id", "rho", "part"} - set(pairs.columns)
    if missing:
        raise ValueError(f"pairs lack the columns {sorted(missing)}")
    unknown = sorted(set(pairs["part"]) - set(PARTS))
    if unknown:
        raise ValueError(f"pairs have unknown parts {unknown}; expected {list(PARTS)}")
    traj = pairs["traj_index"].to_numpy(np.int64)
    if len(traj) and (traj.min() < 0 or traj.max() >= n_traj):
        raise ValueError(f"traj_index must lie in [0, {n_traj}), got [{traj.min()}, {traj.max()}]")
    out = {}
    for name in PARTS:
        rows = pairs[pairs["part"] == name]
        rho = rows["rho"].to_numpy(np.float64)
        out[name] = _Part(
            np.array([formula_row[int(f)] for f in rows["formula_id"]], dtype=np.int64),
            rows["traj_index"].to_numpy(np.int64),
            rho,
            torch.tanh(torch.from_numpy(rho / rho_scale)).float(),
        )
    if not len(out["train"].rho):
        raise ValueError("pairs have no 'train' rows to pre-train on")
    return out


@torch.no_grad()
def _evaluate(model: _PretrainModel, graphs: FormulaGraphs, traj: torch.Tensor, part: _Part, delta: float) -> dict:
    """Loss, sign accuracy (ρ = 0 and r̂ = 0 count as positive) and Spearman ρ of r̂ vs ρ on one part."""
    model.eval()
    pred = torch.cat(
        [
            model(graphs, traj, part.formula[i : i + EVAL_BATCH], part.traj[i : i + EVAL_BATCH])
            for i in range(0, len(part.rho), EVAL_BATCH)
        ]
    )
    model.train()
    r_hat = pred.numpy().astype(np.float64)
    spearman = spearmanr(r_hat, part.rho).statistic if len(r_hat) > 1 and np.ptp(r_hat) > 0 else float("nan")
    return {
        "loss": float(huber(pred, part.target, delta).mean()),
        "sign_accuracy": float(np.mean((r_hat >= 0) == (part.rho >= 0))),
        "spearman": float(spearman),
    }


def _evaluation(model: _PretrainModel, graphs: FormulaGraphs, traj: torch.Tensor, parts: dict, delta: float) -> dict:
    """``{part}_{metric}`` for the validation and unseen-parameter parts that have rows."""
    out = {}
    for name in PARTS[1:]:
        if len(parts[name].rho):
            out.update({f"{name}_{k}": v for k, v in _evaluate(model, graphs, traj, parts[name], delta).items()})
    return out


def _train_epoch(
    model: _PretrainModel,
    optimiser: torch.optim.Optimizer,
    data: tuple[FormulaGraphs, torch.Tensor, _Part],
    cfg: PretrainConfig,
    rng: np.random.Generator,
    bar: tqdm,
) -> float:
    """One pass over the train rows in a seeded random order; the mean minibatch loss (weighted by size)."""
    graphs, traj, part = data
    order = rng.permutation(len(part.rho))
    total = 0.0
    for start in range(0, len(order), cfg.batch_size):
        rows = order[start : start + cfg.batch_size]
        pred = model(graphs, traj, part.formula[rows], part.traj[rows])
        loss = huber(pred, part.target[torch.from_numpy(rows)], cfg.huber_delta).mean()
        optimiser.zero_grad(set_to_none=True)
        loss.backward()
        optimiser.step()
        total += loss.item() * len(rows)
        bar.update(1)
        bar.set_postfix(loss=f"{loss.item():.4f}")
    return total / len(order)


def pretrain_encoder(
    encoder_cfg: EncoderConfig,
    pretrain_cfg: PretrainConfig,
    signals: Sequence[str],
    formula_texts: Mapping[int, str],
    trajectories: np.ndarray,
    pairs: pd.DataFrame,
    tracker: Tracker,
) -> tuple[STLEncoder, list[dict[str, float]]]:
    """Pre-train E_STL on S_pre and return it with the per-epoch metrics.

    ``trajectories`` (N_traj, T, M) are the episode signals ρ was computed on, indexed by the pairs'
    ``traj_index``; ``pairs`` has columns traj_index, formula_id, rho, part (train | validation |
    unseen_parameter). The metrics list starts with epoch 0, an evaluation before any update (its
    train_loss over all train rows), then one entry per epoch (train_loss the mean minibatch loss of
    that epoch); each entry is also logged with ``tracker.log_metrics(..., step=epoch)``.
    """
    cfg = pretrain_cfg
    if len(signals) != encoder_cfg.n_signals:
        raise ValueError(f"encoder config has n_signals={encoder_cfg.n_signals} but signals are {list(signals)}")
    absent = sorted(set(pairs["formula_id"].astype(int)) - set(formula_texts))
    if absent:
        raise ValueError(f"pairs reference formula ids without a text: {absent[:10]}")
    ids = sorted(set(pairs["formula_id"].astype(int)))
    graphs = FormulaGraphs([formula_texts[i] for i in ids], signals)
    traj = torch.as_tensor(np.asarray(trajectories), dtype=torch.float32)
    parts = _parts(pairs, {f: row for row, f in enumerate(ids)}, traj.shape[0], cfg.rho_scale)
    torch.manual_seed(cfg.seed)
    encoder = STLEncoder(encoder_cfg)
    model = _PretrainModel(encoder, cfg, traj.shape[2])
    optimiser = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    rng = np.random.default_rng(derive_seed(cfg.seed, STAGE, "batch_order"))
    start = {"train_loss": _evaluate(model, graphs, traj, parts["train"], cfg.huber_delta)["loss"]}
    history = [_record(tracker, 0, {**start, **_evaluation(model, graphs, traj, parts, cfg.huber_delta)})]
    steps = -(-len(parts["train"].rho) // cfg.batch_size)
    disabled = os.environ.get("LVLA_PROGRESS") == "0"
    with tqdm(total=cfg.epochs * steps, desc="pretrain_encoder", file=sys.stderr, disable=disabled) as bar:
        for epoch in range(1, cfg.epochs + 1):
            loss = _train_epoch(model, optimiser, (graphs, traj, parts["train"]), cfg, rng, bar)
            metrics = {"train_loss": loss, **_evaluation(model, graphs, traj, parts, cfg.huber_delta)}
            history.append(_record(tracker, epoch, metrics))
    encoder.eval()
    return encoder, history


def _record(tracker: Tracker, epoch: int, metrics: dict[str, float]) -> dict[str, float]:
    """Log ``metrics`` at step ``epoch`` and return them with an ``epoch`` entry."""
    tracker.log_metrics(metrics, step=epoch)
    return {"epoch": epoch, **metrics}
