"""The corridor QP: exact equalities, margins, the exact optimum by hand, factorization reuse."""

from __future__ import annotations

import numpy as np
import pytest

from lvla.crate.plan import _attractors, _corridors, inner_box
from lvla.crate.qp import DAQP_EQUALITY, DAQP_INEQUALITY, CorridorQP, constraint_senses, equality_matrix
from lvla.crate.timing import allocate
from tests.crate.instances import SMALL, two_walls
from tests.defaults import qp_config


def _qp():
    instance = two_walls()
    from collections import Counter

    corridor = _corridors(instance, SMALL, Counter())[0]
    inner = np.stack([inner_box(t) for t in instance.targets])
    durations = allocate(corridor.lengths, corridor.leg_ends, 10.0, 10.0, 30.0)
    return (
        instance,
        corridor,
        CorridorQP(corridor.boxes, dict(zip(corridor.leg_ends, inner, strict=True)), durations, qp_config()),
    )


def test_constant_trajectory_satisfies_every_equality():
    a_eq = equality_matrix(4, 5, np.array([0.5, 1.0, 2.0, 0.7]))
    assert np.abs(a_eq[1:] @ np.ones(24)).max() < 1e-12  # all but the start row vanish on constants
    assert a_eq.shape == (1 + 4 + 4 * 3, 24)


def test_reuse_and_fresh_both_meet_the_original_constraints_exactly():
    instance, corridor, qp = _qp()
    rng = np.random.default_rng(0)
    for _ in range(6):
        start = rng.uniform(instance.start[0], instance.start[1])
        attractors = _attractors(corridor.boxes, 0.1, rng)
        for solve in (qp.solve, qp.solve_fresh):
            ctrl, status = solve(start, attractors)
            assert status == "solved"
            x = ctrl.reshape(-1, 3)
            np.testing.assert_allclose(x[0], start, atol=1e-12)
            assert np.abs(qp.A_eq[1:] @ x).max() < 1e-9  # rest and continuity, to rounding
            assert ((x >= qp.lo - 1e-9) & (x <= qp.hi + 1e-9)).all()  # every control point in its box


def test_attractors_pull_the_solution():
    instance, corridor, qp = _qp()
    start = instance.start.mean(axis=0)
    low = corridor.boxes[:, 0] + 0.05 * (corridor.boxes[:, 1] - corridor.boxes[:, 0])
    high = corridor.boxes[:, 1] - 0.05 * (corridor.boxes[:, 1] - corridor.boxes[:, 0])
    a, _ = qp.solve(start, low)
    b, _ = qp.solve(start, high)
    assert (b[:, 2, 2] - a[:, 2, 2]).mean() > 0  # mid control points follow the attractors in z


def _one_segment(reach_hi: float) -> CorridorQP:
    """One 3 s segment in a 10 m box; its end point must reach [-5, reach_hi] on every axis."""
    box = np.array([[[-5.0] * 3, [5.0] * 3]])
    return CorridorQP(box, {0: np.array([[-5.0] * 3, [reach_hi] * 3])}, np.array([3.0]), qp_config())


def test_one_segment_optimum_by_hand():
    # Rest at both ends leaves c = (s, s, s, e, e, e): ∇⁴c = 3(s - e)(1, -1), so with D = 5!∇⁴ and Ḡ the
    # degree-1 Bernstein Gram [[1/3, 1/6], [1/6, 1/3]] the snap cost is 120² · 9 (e - s)² / 3 · Δ⁻⁷ = k (e - s)²,
    # k = 43200 / 3⁷, and the midpoint is (s + e) / 2. At s = 0, minimising k e² + λ (e/2 - α)² gives
    # e = λα / (2k + λ/2) = 2.4 / (39.50617 + 4) = 0.0551646 on every axis.
    k, lam, alpha = 43200 / 3**7, 8.0, 0.3
    expected = lam * alpha / (2 * k + lam / 2)
    ctrl, status = _one_segment(reach_hi=5.0).solve(np.zeros(3), np.full((1, 3), alpha))
    assert status == "solved" and expected == pytest.approx(0.0551646, rel=1e-6)
    np.testing.assert_allclose(ctrl[0, :3], 0.0, atol=1e-12)
    np.testing.assert_allclose(ctrl[0, 3:], expected, rtol=1e-10)


def test_an_active_bound_holds_the_optimum_at_the_tightened_bound():
    # The reach box ends at 0.02 < 0.0552: a 1-D strictly convex optimum is the bound, shrunk by box_margin.
    ctrl, status = _one_segment(reach_hi=0.02).solve(np.zeros(3), np.full((1, 3), 0.3))
    assert status == "solved"
    np.testing.assert_allclose(ctrl[0, 3:], 0.02 - qp_config().box_margin, rtol=1e-10)


def test_rows_whose_bounds_meet_are_equalities():
    senses = constraint_senses(np.array([0.0, 2.0, -1.0]), np.array([1.0, 2.0, -1.0]))
    assert senses.tolist() == [DAQP_INEQUALITY, DAQP_EQUALITY, DAQP_EQUALITY] and senses.dtype == np.int32


def test_every_solve_is_the_exact_optimum():
    instance, corridor, qp = _qp()
    rng = np.random.default_rng(1)
    start, attractors = rng.uniform(instance.start[0], instance.start[1]), _attractors(corridor.boxes, 0.1, rng)
    for axis in range(3):
        for factorized in (True, False):
            result = qp._solve_axis(start, attractors, axis, factorized)
            assert result.status == "solved" and result.active >= 1 and result.stationarity < 1e-9


def test_infeasible_draws_are_reported_not_raised():
    # A 1 s segment cannot travel 4 m at rest on both ends within v_max 5 and a_max 10: the QP is infeasible.
    box = np.array([[[-5.0] * 3, [5.0] * 3]])
    far = CorridorQP(box, {0: np.array([[3.9] * 3, [4.1] * 3])}, np.array([1.0]), qp_config())
    assert far.solve(np.zeros(3), np.full((1, 3), 2.0)) == (None, "infeasible")
