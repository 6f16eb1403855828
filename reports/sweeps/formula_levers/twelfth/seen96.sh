#!/bin/bash
# usage: seen96.sh : the 96 x 4 Seen entries of the eleventh sitting (curate is prefix-stable: the run's 24 x 3 are
# their first), written to $G/big; the run's params.yaml is restored after.
set -eo pipefail
source "$(dirname "$0")/env.sh"
cd $H; mkdir -p $G/big
cp params.yaml $G/params.orig.yaml
trap 'cp $G/params.orig.yaml $H/params.yaml' EXIT
sed -i 's/^    seen: 24 /    seen: 96 /; s/^    initial_states: 3 /    initial_states: 4 /' params.yaml
grep -q "^    seen: 96 " params.yaml && grep -q "^    initial_states: 4 " params.yaml
B=$G/big
python pipeline/curate.py --trajectories artifacts/crate/trajectories.parquet --envs artifacts/scenes/envs.parquet \
  --robustness artifacts/monitor/robustness.parquet --bank artifacts/formulas/bank.parquet --groups $B/groups.parquet \
  --demos $B/demos.parquet --pairs $B/pairs.parquet --pretrain $B/pretrain.parquet --entries $B/entries.parquet \
  --stats $B/stats.json > $B/curate.log 2>&1
python - <<'PY'
import os
import pyarrow.compute as pc
import pyarrow.parquet as pq
from lvla.artifacts import write_parquet
from lvla.curate.tables import ENTRIES_SCHEMA
big = os.environ["G"] + "/big"
t = pq.read_table(big + "/entries.parquet")
seen = t.filter(pc.equal(t["split"], "seen"))
write_parquet(seen, big + "/seen96.parquet", ENTRIES_SCHEMA)
print(len(t), "entries;", len(seen), "Seen, x", len(seen["initial_states"][0]), "initial states")
PY
