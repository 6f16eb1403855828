"""`lvla bench stl` on a small size: it runs, compares like with like, and reports (no timing asserted)."""

from __future__ import annotations

import numpy as np

from lvla.bench.stl import report, run_stl_bench, synthetic_trajectories
from lvla.cli import main
from tests.defaults import params_with

TEXTS = ["eventually[0:40](always[0:9](x >= 3.0))", "(always[5:80](z <= 2.5)) or (eventually[0:30](y >= 4.0))"]
RANGES = [(0.5, 9.5), (0.5, 7.5), (0.2, 3.0)]


def test_synthetic_trajectories_stay_in_the_workspace():
    traj = synthetic_trajectories(20, 300, RANGES, np.random.default_rng(0))
    assert traj.shape == (20, 300, 3)
    lo, hi = np.array(RANGES).T
    assert (traj >= lo - 1e-9).all() and (traj <= hi + 1e-9).all()
    assert np.abs(np.diff(traj, axis=1)).max() < 1.0  # smooth: no teleporting


def test_bench_compares_identical_values():
    result = run_stl_bench(
        TEXTS, ("x", "y", "z"), RANGES, n_formulas=2, n_trajectories=5, steps=120, scale_trajectories=20
    )
    assert result.identical and result.max_abs_diff == 0.0 and result.n_pairs == 10
    assert result.rtamt_per_s > 0 and result.vectorized_per_s > 0
    text = report(result, 2, 5, 120)
    assert "values identical     : yes" in text and "target >= 500x" in text


def test_cli_bench_runs(capsys, monkeypatch, tmp_path):
    params = tmp_path / "params.yaml"
    params.write_text(
        params_with({"formulas": {"per_structure": {"train": 1, "unseen_parameter": 1, "unseen_structure": 1}}})
    )
    code = main(["bench", "stl", "--params", str(params), "--formulas", "3", "--trajectories", "4", "--scale", "10"])
    out = capsys.readouterr().out
    assert "rtamt 0.4.10 offline" in out and "values identical     : yes" in out
    assert code in (0, 1)  # 1 only when the ratio target is missed on this machine: timing is not asserted here
