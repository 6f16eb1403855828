"""Stage `monitor`: ρ(s, φ) of every bank formula on every CRATE trajectory, spot-checked against rtamt."""

from __future__ import annotations

import time
from types import SimpleNamespace

import numpy as np
from _common import run_stage

from lvla import config
from lvla.artifacts import read_table, write_parquet
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays
from lvla.monitor.check import require_rtamt_agreement, robustness_matrix, rtamt_spot_check
from lvla.monitor.episodes import episode_signals
from lvla.monitor.tables import ROBUSTNESS_SCHEMA, robustness_table
from lvla.seeds import rng_for
from lvla.stl.tables import BANK_SCHEMA
from lvla.tracking import Tracker


def monitor(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    cfg, names = params.monitor, params.stl.signals
    trajectories = read_table(io.trajectories, TRAJECTORIES_SCHEMA, "crate")
    bank = read_table(io.bank, BANK_SCHEMA, "formulas").to_pandas()
    signals = episode_signals(column_arrays(trajectories, "position"), cfg.episode_steps)
    started = time.perf_counter()
    rho = robustness_matrix(signals, bank.text.tolist(), names, cfg.backend)
    seconds = time.perf_counter() - started
    worst = rtamt_spot_check(
        signals, bank.text.tolist(), rho, names, cfg.rtamt_check_pairs, rng_for(params.seed, "monitor", "rtamt_check")
    )
    tracker.log_metrics(
        {
            "evaluations": rho.size,
            "evaluations_per_s": rho.size / seconds,
            "rtamt_max_abs_diff": worst,
            "satisfied_fraction": float((rho >= 0).mean()),
        }
    )
    require_rtamt_agreement(worst)
    traj_ids = trajectories.column("traj_id").to_numpy()
    write_parquet(robustness_table(traj_ids, bank.formula_id.to_numpy(), rho), io.robustness, ROBUSTNESS_SCHEMA)
    return (
        f"{rho.size:,} robustness values ({len(traj_ids)} trajectories x {len(bank)} formulas) in {seconds:.1f} s "
        f"({rho.size / seconds:,.0f}/s), {np.mean(rho >= 0):.1%} satisfied, rtamt spot check max |diff| {worst:.1g}"
    )


if __name__ == "__main__":
    run_stage("monitor", monitor, paths=("trajectories", "bank", "robustness"))
