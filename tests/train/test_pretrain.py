"""Pre-training E_STL on robust semantics: the loss, the loop on a tiny S_pre, checkpoints."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
import torch

from lvla.artifacts import ArtifactError
from lvla.models.encoder_checkpoint import load_encoder, save_encoder
from lvla.models.stl_encoder import STLEncoder
from lvla.stl.parser import to_text
from lvla.stl.robustness import robustness
from lvla.stl.templates import STRUCTURES, SamplerRanges, sample_formula
from lvla.tracking import NullTracker
from lvla.train.huber import huber
from lvla.train.pretrain import pretrain_encoder
from tests.defaults import encoder_config, pretrain_config

SIGNALS = ("x", "y", "z")
T = 101
ENC = encoder_config(width=32, layers=3, out_dim=32)
CFG = pretrain_config(epochs=12, batch_size=64, lr=3e-3, traj_width=32, head_width=64, seed=3)


def test_huber_by_hand():
    pred = torch.tensor([0.5, -0.5, 2.0, -3.0, 1.0, 0.0])
    target = torch.zeros(6)
    # |r| <= 1: r²/2; beyond: |r| - 1/2
    torch.testing.assert_close(huber(pred, target, 1.0), torch.tensor([0.125, 0.125, 1.5, 2.5, 0.5, 0.0]))
    # δ = 0.5: 0.4 -> 0.08; 1 - 0.2 = 0.8 -> 0.5 * (0.8 - 0.25) = 0.275; at |r| = δ both branches give 0.125
    got = huber(torch.tensor([0.4, 1.0, 0.5]), torch.tensor([0.0, 0.2, 1.0]), 0.5)
    torch.testing.assert_close(got, torch.tensor([0.08, 0.275, 0.125]))
    x, y = torch.randn(50), torch.randn(50)
    expected = torch.nn.functional.huber_loss(x, y, delta=0.7)
    torch.testing.assert_close(huber(x, y, 0.7).mean(), expected)
    with pytest.raises(ValueError, match="positive"):
        huber(x, y, 0.0)


def _trajectories(n: int, rng: np.random.Generator) -> np.ndarray:
    """Piecewise-linear flights through 5 random waypoints in a 10 x 8 x 3 m room, shape (n, T, 3)."""
    knots = np.linspace(0, T - 1, 5)
    points = rng.uniform([0.0, 0.0, 0.0], [10.0, 8.0, 3.0], size=(n, 5, 3))
    steps = np.arange(T)
    return np.stack([np.stack([np.interp(steps, knots, p[:, k]) for k in range(3)], axis=1) for p in points])


@pytest.fixture(scope="module")
def synthetic() -> tuple[dict[int, str], np.ndarray, pd.DataFrame]:
    """S_pre over 200 trajectories and 20 formulas (16 seen, 4 evaluation-only), with exact ρ."""
    rng = np.random.default_rng(7)
    ranges = SamplerRanges(SIGNALS, {"x": (0.5, 9.5), "y": (0.5, 7.5), "z": (0.2, 2.8)}, T - 1, 5, 2)
    structures = [STRUCTURES[i] for i in rng.choice(len(STRUCTURES), 20, replace=False)]
    texts = {100 + j: to_text(sample_formula(s, ranges, rng)) for j, s in enumerate(structures)}
    traj = _trajectories(200, rng)
    rho = robustness(list(texts.values()), traj, SIGNALS)  # (200, 20)
    i, j = np.meshgrid(np.arange(200), np.arange(20), indexing="ij")
    pairs = pd.DataFrame({"traj_index": i.ravel(), "formula_id": j.ravel() + 100, "rho": rho.ravel()})
    part = np.where(pairs["traj_index"] < 160, "train", "validation")
    pairs["part"] = np.where(pairs["formula_id"] >= 116, "unseen_parameter", part)
    return texts, traj, pairs


@pytest.fixture(scope="module")
def trained(synthetic) -> tuple[STLEncoder, list[dict], NullTracker]:
    texts, traj, pairs = synthetic
    tracker = NullTracker()
    encoder, history = pretrain_encoder(ENC, CFG, SIGNALS, texts, traj, pairs, tracker)
    return encoder, history, tracker


def test_pretraining_loss_falls_and_validation_signs_are_learned(trained):
    _, history, _ = trained
    print(
        "\n".join(f"{h['epoch']:2d} " + " ".join(f"{k}={v:.3f}" for k, v in h.items() if k != "epoch") for h in history)
    )
    assert [h["epoch"] for h in history] == list(range(CFG.epochs + 1))
    assert history[-1]["train_loss"] < 0.6 * history[0]["train_loss"]
    assert history[-1]["validation_loss"] < 0.6 * history[0]["validation_loss"]
    assert history[-1]["validation_sign_accuracy"] > 0.75
    assert history[-1]["validation_spearman"] > 0.5
    assert all(np.isfinite(h["unseen_parameter_loss"]) for h in history)


def test_metrics_are_logged_per_epoch(trained):
    _, history, tracker = trained
    assert [step for step, _ in tracker.metrics] == list(range(CFG.epochs + 1))
    names = {"train_loss"} | {
        f"{p}_{m}" for p in ("validation", "unseen_parameter") for m in ("loss", "sign_accuracy", "spearman")
    }
    assert all(set(m) == names for _, m in tracker.metrics)
    assert tracker.metrics[-1][1] == {k: v for k, v in history[-1].items() if k != "epoch"}


def test_same_seed_gives_identical_weights(synthetic):
    texts, traj, pairs = synthetic
    small = pairs[pairs["formula_id"] < 108].iloc[::3]
    cfg = pretrain_config(epochs=1, batch_size=64, traj_width=16, head_width=16, seed=11)
    runs = [pretrain_encoder(ENC, cfg, SIGNALS, texts, traj, small, NullTracker())[0] for _ in range(2)]
    other = pretrain_encoder(
        ENC, pretrain_config(**{**cfg.__dict__, "seed": 12}), SIGNALS, texts, traj, small, NullTracker()
    )[0]
    a, b, c = (r.state_dict() for r in (*runs, other))
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert not all(torch.equal(a[k], c[k]) for k in a)


def test_checkpoint_round_trip(trained, tmp_path):
    encoder, _, _ = trained
    path = save_encoder(encoder, ENC, SIGNALS, tmp_path / "models" / "stl_encoder.pt")
    loaded = load_encoder(path, expected_cfg=ENC, expected_signals=SIGNALS)
    assert loaded.cfg == ENC
    formulas = ["eventually[0:53](z >= 0.96)", "(x >= 1.0) and (always[3:9](y <= 2.0))"]
    with torch.no_grad():
        torch.testing.assert_close(loaded.encode(formulas, SIGNALS), encoder.encode(formulas, SIGNALS), rtol=0, atol=0)
    state = torch.load(path, weights_only=True)
    assert set(state) == {"weights", "config", "signals"} and state["signals"] == list(SIGNALS)


def test_checkpoint_mismatch_names_the_keys(trained, tmp_path):
    encoder, _, _ = trained
    path = save_encoder(encoder, ENC, SIGNALS, tmp_path / "enc.pt")
    other = encoder_config(width=64, layers=3, out_dim=16)
    with pytest.raises(ValueError) as err:
        load_encoder(path, expected_cfg=other)
    assert "checkpoint config differs from the params in: out_dim (checkpoint 32, params 16), width " in str(err.value)
    assert "width (checkpoint 32, params 64)" in str(err.value) and "layers" not in str(err.value)
    with pytest.raises(ValueError, match="signals differ"):
        load_encoder(path, expected_signals=("x", "y", "w"))
    with pytest.raises(ArtifactError, match="pretrain_encoder"):
        load_encoder(tmp_path / "missing.pt")


def test_bad_inputs_are_rejected(synthetic):
    texts, traj, pairs = synthetic
    with pytest.raises(ValueError, match="without a text"):
        pretrain_encoder(ENC, CFG, SIGNALS, {100: texts[100]}, traj, pairs, NullTracker())
    with pytest.raises(ValueError, match="unknown parts"):
        pretrain_encoder(ENC, CFG, SIGNALS, texts, traj, pairs.assign(part="test"), NullTracker())
    with pytest.raises(ValueError, match="traj_index"):
        pretrain_encoder(ENC, CFG, SIGNALS, texts, traj[:10], pairs, NullTracker())
    with pytest.raises(ValueError, match="n_signals"):
        pretrain_encoder(ENC, CFG, ("x", "y"), texts, traj, pairs, NullTracker())
