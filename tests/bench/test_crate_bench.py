"""`lvla bench crate` pieces on one instance: both paths solve the same draws (no timing asserted)."""

from __future__ import annotations

from lvla.bench.crate import bench_reuse, report_reuse
from tests.crate.instances import SMALL, two_walls


def test_reuse_bench_runs_both_paths_on_the_same_draws():
    result = bench_reuse([two_walls()], SMALL, draws=4, seed=0)
    assert result.solves == 3 * 4 * 2  # two routes, four draws, three axes
    assert result.solved_reuse == result.solved_fresh > 0  # the same draws are feasible on both paths
    assert "one factorization per timing" in report_reuse(result, 4)
