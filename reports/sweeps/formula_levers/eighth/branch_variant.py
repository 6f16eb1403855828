"""Plan a branch variant (orig params + OVERLAY) into OUT/crate, its robustness into OUT/monitor, and print how
often a training formula splits a branch from its parent. One worker (the screens keep the other core)."""
import sys
from pathlib import Path
import numpy as np
from lvla import config
from lvla.artifacts import read_table, write_parquet
from lvla.crate.generate import generate, instance_for
from lvla.crate.plan import CrateConfig
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays, trajectories_table
from lvla.monitor.check import robustness_matrix
from lvla.monitor.episodes import episode_signals
from lvla.monitor.tables import ROBUSTNESS_SCHEMA, robustness_table
from lvla.scenes.tables import read_scenes
from lvla.stl.tables import BANK_SCHEMA
overlay, out = sys.argv[1], Path(sys.argv[2])
A = Path("/tmp/s45/artifacts")
params = config.load("/tmp/params.s45.orig.yaml", overlay)
scenes = read_scenes(A / "scenes/envs.parquet", A / "scenes/tasks.parquet")
insts = [instance_for(scenes.warehouses[t.env_id], t) for t in scenes.tasks.values()]
trajs, per = generate(insts, CrateConfig.from_params(params.crate, params.rate_hz), params.seed, runner="threads", workers=1)
(out / "crate").mkdir(parents=True, exist_ok=True); (out / "monitor").mkdir(exist_ok=True)
table = trajectories_table(trajs)
write_parquet(table, out / "crate/trajectories.parquet", TRAJECTORIES_SCHEMA)
bank = read_table(A / "formulas/bank.parquet", BANK_SCHEMA, "formulas").to_pandas()
signals = episode_signals(column_arrays(table, "position"), params.monitor.episode_steps)
rho = robustness_matrix(signals, bank.text.tolist(), params.stl.signals, params.monitor.backend)
write_parquet(robustness_table(table.column("traj_id").to_numpy(), bank.formula_id.to_numpy(), rho), out / "monitor/robustness.parquet", ROBUSTNESS_SCHEMA)
train = (bank.split == "train").to_numpy()
S = np.where(rho >= 0.05, 1, np.where(rho <= -0.05, -1, 0))[:, train]
branch = np.array([t.branch for t in trajs]); key = [(t.env_id, t.task_id, t.route, t.timing, t.draw) for t in trajs]
parent = {k: i for i, (k, b) in enumerate(zip(key, branch)) if b == 0}
sep = [((S[i] * S[parent[key[i]]]) == -1).mean() for i in np.flatnonzero(branch > 0)]
print(f"{overlay}: {len(trajs)} trajectories, {int((branch > 0).sum())} branches; share of training formulas splitting a branch from its parent: mean {np.mean(sep):.4f}, median {np.median(sep):.4f}")
