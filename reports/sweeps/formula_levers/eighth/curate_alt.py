"""Run curate from the worktree's artifacts with params = /tmp/params.s45.orig.yaml + OVERLAY, into OUT/curate."""
import sys, json
from pathlib import Path
from lvla import config
from lvla.artifacts import read_table, write_json, write_parquet
from lvla.crate.tables import STARTS_COLUMNS, TRAJECTORIES_SCHEMA, starts_frame
from lvla.curate.construct import CurateConfig, curate
from lvla.curate.tables import DEMOS_SCHEMA, ENTRIES_SCHEMA, GROUPS_SCHEMA, PAIRS_SCHEMA, PRETRAIN_SCHEMA
from lvla.monitor.tables import ROBUSTNESS_SCHEMA
from lvla.scenes.tables import read_warehouses
from lvla.stl.tables import BANK_SCHEMA
overlay, out = sys.argv[1], Path(sys.argv[2]) / "curate"
import os
A = Path("/tmp/s45/artifacts")
D = Path(os.environ.get("DATA", "/tmp/s45/artifacts"))
params = config.load("/tmp/params.s45.orig.yaml", overlay)
rollouts = starts_frame(read_table(D / "crate/trajectories.parquet", TRAJECTORIES_SCHEMA, "crate", columns=STARTS_COLUMNS))
regions = {e: w.start_box for e, w in read_warehouses(A / "scenes/envs.parquet").items()}
rob = read_table(D / "monitor/robustness.parquet", ROBUSTNESS_SCHEMA, "monitor").to_pandas()
bank = read_table(A / "formulas/bank.parquet", BANK_SCHEMA, "formulas").to_pandas()
res = curate(rollouts, regions, rob, bank, CurateConfig.from_params(params.curate), params.seed)
out.mkdir(parents=True, exist_ok=True)
for name, frame, schema in (("groups", res.groups, GROUPS_SCHEMA), ("demos", res.demos, DEMOS_SCHEMA), ("pairs", res.pairs, PAIRS_SCHEMA), ("pretrain", res.pretrain, PRETRAIN_SCHEMA), ("eval_entries", res.entries, ENTRIES_SCHEMA)):
    write_parquet(frame, out / f"{name}.parquet", schema)
write_json(res.stats, out / "stats.json")
print(res.stats["ours"])
