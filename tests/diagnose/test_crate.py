"""`lvla diagnose crate`: the outcomes of the stage's own solves, and two crate outputs compared by hand."""

from __future__ import annotations

import numpy as np
import pytest

from lvla.crate.plan import plan_instance
from lvla.crate.qp import CorridorQP
from lvla.diagnose.crate import _recorded_solves, compare, compare_lines, solve_statuses, status_lines
from lvla.errors import ArtifactError
from tests.crate.instances import SMALL, two_walls


def test_every_solve_is_counted_and_the_trajectories_are_the_stages():
    original = CorridorQP._solve_axis
    r = solve_statuses([two_walls()], SMALL, seed=3)
    assert CorridorQP._solve_axis is original  # the stage's solver is left as it was
    assert r["trajectories"] == len(plan_instance(two_walls(), SMALL, seed=3)[0]) == SMALL.max_trajectories
    assert r["solves"] == sum(r["by_status"].values()) >= 3 * r["trajectories"]  # three axes per kept draw at least
    assert r["by_status"]["solved"] >= 3 * r["trajectories"] and r["median_active"] >= 1
    assert r["max_stationarity"] < 1e-8  # every kept solve is the QP's optimum, to rounding
    assert status_lines(r)[0].startswith(f"crate QPs: {r['solves']} axis solves over 1 instances")


def test_the_recorder_restores_the_solver_when_planning_fails():
    original, log = CorridorQP._solve_axis, []
    with pytest.raises(RuntimeError), _recorded_solves(log):
        raise RuntimeError("planning failed")
    assert CorridorQP._solve_axis is original and log == []


def test_compare_gives_the_largest_difference_per_trajectory():
    a = {0: np.zeros((3, 3)), 1: np.zeros((2, 3)), 2: np.ones((4, 3))}
    b = {0: np.zeros((3, 3)), 1: np.zeros((2, 3)), 2: np.ones((4, 3))}
    b[0][1, 2], b[0][2, 0] = 2e-3, -5e-3  # trajectory 0: max |Δ| 5e-3
    b[1][0, 1] = 5e-7  # trajectory 1: 5e-7; trajectory 2: 0
    r = compare(a, b)
    assert r["trajectories"] == 3 and r["max_m"] == pytest.approx(5e-3) and r["median_m"] == pytest.approx(5e-7)
    assert r["differing_by_more_than"] == {"1e-09": 2, "1e-06": 1, "0.001": 1}
    assert "max |Δ position| 0.005 m" in compare_lines(r)[0]


def test_compare_names_outputs_of_other_params():
    with pytest.raises(ArtifactError, match="different trajectories .1 ids in one only, e.g. .2.."):
        compare({0: np.zeros((1, 3)), 2: np.zeros((1, 3))}, {0: np.zeros((1, 3))})
    with pytest.raises(ArtifactError, match="trajectories .0. have different lengths"):
        compare({0: np.zeros((1, 3))}, {0: np.zeros((2, 3))})
