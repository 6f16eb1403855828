"""python tgt_crate.py N TRIES OUT: targeted_premise.py's φ-targeted branches (every task: N >= 60) written as the
crate and monitor stages' tables into OUT/crate and OUT/monitor, for curate, render and the STL-SFT screens.
PLANNER=targeted_any (with ../tenth on PYTHONPATH): the tenth sitting's planner for every template instead."""
import importlib
import os
import sys
from pathlib import Path
from lvla.artifacts import read_table, write_parquet
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays, trajectories_table
from lvla.monitor.check import robustness_matrix
from lvla.monitor.episodes import episode_signals
from lvla.monitor.tables import ROBUSTNESS_SCHEMA, robustness_table
from lvla.stl.tables import BANK_SCHEMA
planner = importlib.import_module(os.environ.get("PLANNER", "targeted_premise"))
A, N, counts, params, planned, rows = (getattr(planner, k) for k in ("A", "N", "counts", "params", "planned", "rows"))
out = Path(sys.argv[3])
trajs = planned(N)
(out / "crate").mkdir(parents=True, exist_ok=True); (out / "monitor").mkdir(exist_ok=True)
table = trajectories_table(trajs)
write_parquet(table, out / "crate/trajectories.parquet", TRAJECTORIES_SCHEMA)
bank_t = read_table(A / "formulas/bank.parquet", BANK_SCHEMA, "formulas").to_pandas()
signals = episode_signals(column_arrays(table, "position"), params.monitor.episode_steps)
rho = robustness_matrix(signals, bank_t.text.tolist(), params.stl.signals, params.monitor.backend)
write_parquet(robustness_table(table.column("traj_id").to_numpy(), bank_t.formula_id.to_numpy(), rho), out / "monitor/robustness.parquet", ROBUSTNESS_SCHEMA)
print("trajectories", len(trajs), "targeted branches", len(rows), dict(counts))
