"""Smooth robust semantics: hand values, convergence to the exact value, gradients."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
from hypothesis import given, settings

from lvla.stl.robustness import robustness
from lvla.stl.smooth import smooth_robustness
from tests.stl.strategies import formulas

TRAJ = torch.tensor([[[3.0, 0.0, 1.0], [3.0, 0.0, 1.0], [2.0, 2.0, 1.0], [5.0, 0.0, 1.0], [0.0, 3.0, 1.0]]])


def test_hand_computed_soft_max_and_min():
    beta = 2.0
    # x >= 2 over [1, 3] -> values 1, 0, 3
    soft_max = math.log(math.exp(2 * 1) + math.exp(2 * 0) + math.exp(2 * 3)) / 2
    soft_min = -math.log(math.exp(-2 * 1) + math.exp(-2 * 0) + math.exp(-2 * 3)) / 2
    got = smooth_robustness(["eventually[1:3](x >= 2)", "always[1:3](x >= 2)"], TRAJ, beta)[0]
    assert got[0].item() == pytest.approx(soft_max, abs=1e-6)
    assert got[1].item() == pytest.approx(soft_min, abs=1e-6)
    # and of ρ1(0) = 1 and ρ2(0) = -1
    conj = -math.log(math.exp(-2 * 1) + math.exp(2 * 1)) / 2
    assert smooth_robustness(["(x >= 2) and (y >= 1)"], TRAJ, beta)[0, 0].item() == pytest.approx(conj, abs=1e-6)


def test_soft_until_hand_computed():
    # (x >= 2) U[1,2] (y >= 1): ρ1 = 1, 1, 0; ρ2 = -1, -1, 1. Terms: p=1 softmin(-1, ρ1(0)=1), p=2 softmin(1, 1, 1)
    beta = 3.0

    def softmin(*v):
        return -math.log(sum(math.exp(-beta * x) for x in v)) / beta

    terms = [softmin(-1, 1), softmin(1, 1, 1)]
    expected = math.log(sum(math.exp(beta * t) for t in terms)) / beta
    got = smooth_robustness(["(x >= 2) until[1:2] (y >= 1)"], TRAJ, beta)[0, 0].item()
    assert got == pytest.approx(expected, abs=1e-6)


@settings(max_examples=40)
@given(formulas(max_leaves=5, max_b=6))
def test_approaches_exact_as_temperature_grows(f):
    rng = np.random.default_rng(0)
    traj = rng.normal(size=(4, 12, 3)).cumsum(axis=1)
    exact = robustness([f], traj)[:, 0]
    finite = np.isfinite(exact)
    errors = []
    for beta in (10.0, 100.0, 1000.0):
        smooth = smooth_robustness([f], torch.tensor(traj), beta)[:, 0].numpy()
        np.testing.assert_array_equal(np.isinf(smooth), ~finite)  # same windows past the end
        errors.append(np.abs(smooth[finite] - exact[finite]).max(initial=0.0))
    # each soft operator is off by at most log(n)/β, so the error shrinks ~10x per step
    assert errors[2] <= errors[0] / 5 + 1e-9
    assert errors[2] < 0.1


def test_gradient_reaches_the_trajectory():
    traj = TRAJ.clone().requires_grad_(True)
    rho = smooth_robustness(["always[0:4](eventually[0:1](x >= 2))", "(x >= 2) until[1:3] (y >= 1)"], traj, 5.0)
    rho.sum().backward()
    assert torch.isfinite(traj.grad).all()
    assert traj.grad[..., :2].abs().sum() > 0  # x and y matter
    assert traj.grad[..., 2].abs().sum() == 0  # z does not appear


def test_beta_must_be_positive():
    with pytest.raises(ValueError, match="beta"):
        smooth_robustness(["x >= 1"], TRAJ, 0.0)
