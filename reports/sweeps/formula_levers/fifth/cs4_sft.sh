#!/bin/bash
# after chain8: Seen rollouts of the shared-start base and its STL-SFT (default recipe), in /tmp/screen2
set -eo pipefail
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen2/src PREFECT_HOME=/tmp/screen2/.prefect
cd /tmp/screen2
OUT=/tmp/screens/cs4; mkdir -p $OUT
dvc repro curate pretrain_encoder > $OUT/data_repro.log 2>&1
cmd() { grep -A1 "Running stage '$1'" /tmp/screens/cmds.txt | grep '^>' | sed 's/^> //'; }
python - <<'PY'
import pyarrow.compute as pc, pyarrow.parquet as pq
e = pq.read_table("artifacts/curate/eval_entries.parquet")
pq.write_table(e.filter(pc.equal(e["split"], "seen")), "/tmp/screens/cs4/seen_entries.parquet")
PY
ev() { cmd eval@$1 | sed "s#--entries [^ ]*#--entries $OUT/seen_entries.parquet#; s#--rollouts [^ ]*#--rollouts $OUT/rollouts_$1.parquet#; s#--swapped [^ ]*#--swapped $OUT/swapped_$1.parquet#; s#--summary [^ ]*#--summary $OUT/summary_$1.json#"; }
date
eval "$(ev base)" > $OUT/eval_base.log 2>&1
timeout 240 lvla diagnose supervision --out $OUT > $OUT/supervision.log 2>&1 || echo "supervision rc $?" >> $OUT/supervision.log
date
rm -f artifacts/train_state/stl_sft.pt
eval "$(cmd train@stl_sft | sed "s#--metrics [^ ]*#--metrics $OUT/train_stl_sft.json#; s#--history [^ ]*#--history $OUT/train_stl_sft.csv#")" > $OUT/train_stl_sft.log 2>&1
eval "$(ev stl_sft)" > $OUT/eval_stl_sft.log 2>&1
lvla diagnose policy stl_sft --split seen --parts probe > $OUT/probe_stl_sft.log 2>&1 || true
cp artifacts/models/stl_sft.pt $OUT/
date
