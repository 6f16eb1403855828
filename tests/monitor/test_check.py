"""The monitor stage's library: episodes, table layout, rtamt spot check."""

from __future__ import annotations

import numpy as np
import pytest

from lvla.monitor.check import robustness_matrix, rtamt_spot_check
from lvla.monitor.episodes import episode_signals
from lvla.monitor.tables import robustness_table


def test_short_flights_hold_their_final_state():
    a = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 3.0]])
    b = np.array([[5.0, 5.0, 5.0]] * 4)
    out = episode_signals([a, b], 4)
    np.testing.assert_array_equal(out[0], [[0, 0, 0], [1, 2, 3], [1, 2, 3], [1, 2, 3]])
    np.testing.assert_array_equal(out[1], b)
    with pytest.raises(ValueError, match="more than the episode"):
        episode_signals([np.zeros((5, 3))], 4)


def test_table_is_trajectory_major():
    rho = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    table = robustness_table(np.array([10, 11]), np.array([0, 1, 2]), rho).to_pydict()
    assert table["traj_id"] == [10, 10, 10, 11, 11, 11]
    assert table["formula_id"] == [0, 1, 2, 0, 1, 2]
    assert table["rho"] == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]


def test_spot_check_finds_a_wrong_value():
    rng = np.random.default_rng(0)
    signals = rng.normal(size=(6, 40, 3)).cumsum(axis=1)
    texts = ["eventually[0:20](x >= 0.0)", "always[0:30](y <= 1.0)"]
    rho = robustness_matrix(signals, texts, ("x", "y", "z"))
    assert rtamt_spot_check(signals, texts, rho, ("x", "y", "z"), 30, np.random.default_rng(1)) == 0.0
    broken = rho.copy()
    broken[:, 1] += 0.5
    assert rtamt_spot_check(signals, texts, broken, ("x", "y", "z"), 30, np.random.default_rng(1)) == pytest.approx(0.5)


def test_ties_at_thresholds_are_stored_as_the_same_number():
    # Two CPUs' robustness of one tie: exactly 0 and exactly ε⁺ in real arithmetic, a few ulps off in floats.
    cpu_a = np.array([[-8.881784197001252e-16, 0.05 + 1e-15, 0.1234567894]])
    cpu_b = np.array([[2.664535259100376e-15, 0.05 - 2e-16, 0.1234567891]])
    a, b = (robustness_table(np.array([0]), np.arange(3), r).to_pydict()["rho"] for r in (cpu_a, cpu_b))
    assert a == b == [0.0, 0.05, 0.123456789]
    assert str(a[0]) == "0.0" and a[0] >= 0 and a[1] >= 0.05  # -0.0 is stored as 0.0; ε⁺ itself is satisfied
