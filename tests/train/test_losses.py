"""The post-training objectives against hand-computed numbers."""

from __future__ import annotations

import math

import pytest
import torch

from lvla.train.losses import ipo_objective, one_step_actions, smooth_robustness_pairs, spliced_episodes


def _huber(x: float, d: float) -> float:
    return 0.5 * x * x if abs(x) <= d else d * (abs(x) - 0.5 * d)


def test_ipo_two_pair_toy():
    # pair 0: cur fits p+ better than ref (0.8 vs 1.0) and p- worse (1.4 vs 1.2) -> q+ = 0.2, q- = -0.2
    # pair 1: cur fits p+ worse than ref (1.1 vs 0.9) -> the anchor is active; q+ = -0.2, q- = 0
    cur_pos = torch.tensor([0.8, 1.1], requires_grad=True)
    cur_neg = torch.tensor([1.4, 1.0], requires_grad=True)
    ref_pos = torch.tensor([1.0, 0.9], requires_grad=True)
    ref_neg = torch.tensor([1.2, 1.0], requires_grad=True)
    beta, c, delta, lam = 5.0, 1.0, 1.0, 2.0
    loss, terms = ipo_objective(cur_pos, cur_neg, ref_pos, ref_neg, beta, c, delta, lam)
    gaps = [beta * (0.2 - (-0.2)), beta * (-0.2 - 0.0)]  # Δ = 2.0 and -1.0
    ipo = [_huber(g - c, delta) for g in gaps]  # 0.5 and 1.5 (linear branch)
    anchor = [0.0, 0.2]
    expected = sum(i + lam * a for i, a in zip(ipo, anchor, strict=True)) / 2
    assert loss.item() == pytest.approx(expected)
    assert terms["delta"].item() == pytest.approx(sum(gaps) / 2)
    assert terms["delta_positive"].item() == 0.5
    assert terms["anchor"].item() == pytest.approx(0.1)
    loss.backward()
    assert ref_pos.grad is None and ref_neg.grad is None  # stop-gradient on the reference
    # dL/dcur_pos, pair 0: Huber quadratic branch (Δ-c = 1): -(Δ-c)β/2; pair 1: linear branch: -δβ·sign/2 + λ/2
    assert cur_pos.grad.tolist() == pytest.approx([-(gaps[0] - c) * beta / 2, (delta * beta) / 2 + lam / 2])


def test_anchor_inactive_when_the_satisfying_rollout_improves():
    loss, terms = ipo_objective(
        torch.tensor([0.5]), torch.tensor([1.0]), torch.tensor([0.9]), torch.tensor([1.0]), 1.0, 0.0, 1.0, 10.0
    )
    assert terms["anchor"].item() == 0.0 and loss.item() == pytest.approx(0.5 * 0.4**2)


def test_one_step_reconstruction_is_exact_for_the_true_velocity():
    a, eps, t = torch.randn(3, 5, 3), torch.randn(3, 5, 3), torch.tensor([0.2, 0.5, 0.9])
    x_t = t[:, None, None] * eps + (1 - t[:, None, None]) * a
    torch.testing.assert_close(one_step_actions(x_t, eps - a, t), a)


def test_splice_and_smooth_pairs():
    episodes = torch.zeros(2, 10, 3)
    chunks = torch.ones(2, 3, 3)
    out = spliced_episodes(episodes, chunks, [2, 8])
    assert out[0, 3:6].eq(1).all() and out[0, :3].eq(0).all() and out[0, 6:].eq(0).all()
    assert out[1, 9].eq(1).all() and out[1, :9].eq(0).all()  # clipped at the episode's end
    rho = smooth_robustness_pairs(["eventually[0:9](x >= 0.5)", "always[0:9](x <= 0.5)"], out, beta=50.0)
    assert rho[0].item() == pytest.approx(0.5, abs=math.log(10) / 50 + 1e-6)  # soft max over 10 samples
    assert rho[1].item() == pytest.approx(-0.5, abs=math.log(10) / 50 + 1e-6)
