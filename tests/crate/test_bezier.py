"""Bézier pieces: the snap matrix closed form against numerical integration, derivatives, the basis."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from lvla.crate.bezier import bernstein, bernstein_gram, derivative_matrix, evaluate, midpoint_weights, snap_matrix
from tests.crate.checker import de_casteljau, hodograph


@settings(max_examples=30)
@given(st.integers(5, 8), st.floats(0.2, 4.0), st.integers(0, 10**6))
def test_snap_closed_form_equals_integral_of_squared_fourth_derivative(d, duration, seed):
    ctrl = np.random.default_rng(seed).normal(size=d + 1)
    fourth = ctrl[:, None]
    for _ in range(4):
        fourth = hodograph(fourth, duration)
    integral, _ = quad(lambda t: de_casteljau(fourth, np.array([t / duration]))[0, 0] ** 2, 0, duration, limit=200)
    assert ctrl @ snap_matrix(d, duration) @ ctrl == pytest.approx(integral, rel=1e-8, abs=1e-8)


def test_gram_by_quadrature():
    for n in (1, 2, 3):
        numeric = np.array(
            [
                [
                    quad(lambda u, i=i, j=j, n=n: bernstein(n, [u])[0, i] * bernstein(n, [u])[0, j], 0, 1)[0]
                    for j in range(n + 1)
                ]
                for i in range(n + 1)
            ]
        )
        np.testing.assert_allclose(bernstein_gram(n), numeric, atol=1e-12)
    np.testing.assert_allclose(bernstein_gram(1), [[1 / 3, 1 / 6], [1 / 6, 1 / 3]])


def test_derivatives_match_finite_differences():
    rng = np.random.default_rng(0)
    ctrl, durations = rng.normal(size=(3, 6, 3)), np.array([0.7, 1.3, 2.0])
    t = np.linspace(0.05, durations.sum() - 0.05, 50)
    h = 1e-5
    for order in (1, 2):
        numeric = (evaluate(ctrl, durations, t + h, order - 1) - evaluate(ctrl, durations, t - h, order - 1)) / (2 * h)
        kinks = np.isclose(t[:, None], np.cumsum(durations)[None, :-1], atol=2 * h).any(axis=1)
        np.testing.assert_allclose(evaluate(ctrl, durations, t, order)[~kinks], numeric[~kinks], rtol=1e-5, atol=1e-5)


def test_derivative_control_points_and_midpoint():
    ctrl = np.array([0.0, 1.0, 3.0, 2.0, 5.0, 4.0])
    np.testing.assert_allclose(derivative_matrix(5, 1, 2.0) @ ctrl, 5 / 2.0 * np.diff(ctrl))
    np.testing.assert_allclose(derivative_matrix(5, 2, 2.0) @ ctrl, 20 / 4.0 * np.diff(ctrl, 2))
    assert midpoint_weights(5) @ ctrl == pytest.approx(de_casteljau(ctrl[:, None], np.array([0.5]))[0, 0])
    np.testing.assert_allclose(bernstein(5, np.linspace(0, 1, 7)).sum(axis=1), 1.0)
