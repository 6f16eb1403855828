"""The corridor QP: exact equalities, margins, factorization reuse."""

from __future__ import annotations

import numpy as np

from lvla.crate.plan import _attractors, _corridors, inner_box
from lvla.crate.qp import CorridorQP, equality_matrix
from lvla.crate.timing import allocate
from tests.crate.instances import SMALL, two_walls
from tests.defaults import qp_config


def _qp():
    instance = two_walls()
    from collections import Counter

    corridor = _corridors(instance, SMALL, Counter())[0]
    inner = np.stack([inner_box(t) for t in instance.targets])
    durations = allocate(corridor.lengths, corridor.leg_ends, 10.0, 10.0, 30.0)
    return instance, corridor, CorridorQP(corridor.boxes, dict(zip(corridor.leg_ends, inner, strict=True)), durations,
                                          qp_config())  # fmt: skip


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
