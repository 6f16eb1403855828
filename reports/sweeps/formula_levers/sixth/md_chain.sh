#!/bin/bash
set -eo pipefail
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen2/src PREFECT_HOME=/tmp/screen2/.prefect
cd /tmp/screen2
python - <<'PY'
import pyarrow.parquet as pq, pyarrow.compute as pc
t = pq.read_table("artifacts/curate/eval_entries.parquet")
s = t.filter(pc.equal(t["split"], "seen")); print(s.num_rows, "seen entries")
pq.write_table(s, "/tmp/g44/md_seen_entries.parquet")
PY
O=/tmp/g44/md_base; mkdir -p $O
python pipeline/eval.py base --checkpoint artifacts/models/base.pt --entries /tmp/g44/md_seen_entries.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --mjcf artifacts/scenes/mjcf --bank artifacts/formulas/bank.parquet --rollouts $O/rollouts_base.parquet --swapped $O/swapped_base.parquet --summary $O/summary_base.json > $O/eval.log 2>&1
mkdir -p /tmp/g44/md_runsft/seed1 && cp /work/main/artifacts/models/stl_sft.pt /tmp/g44/md_runsft/seed1/stl_sft.pt
WORK=/tmp/screen2 ENTRIES=/tmp/g44/md_seen_entries.parquet EVAL_ONLY=1 /tmp/g44/ms.sh md_runsft - "1"
WORK=/tmp/screen2 ENTRIES=/tmp/g44/md_seen_entries.parquet /tmp/g44/ms.sh md "-" "1 2 3"
