#!/bin/bash
# After train@base in /work/main: check out the same artifacts in /tmp/screen, save the resolved stage commands,
# the Seen entries, and the base's Seen rollouts (the reference for Logic-VLA − base).
set -eo pipefail
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen/src PREFECT_HOME=/tmp/screen/.prefect
cd /tmp/screen
dvc checkout 2>&1 | tail -3 || true
: > /tmp/screens/cmds.txt
touch artifacts/models/stl_sft.pt artifacts/models/logic_vla.pt  # dry runs only check that deps exist
for s in curate train@stl_sft train@logic_vla eval@stl_sft eval@logic_vla eval@base; do dvc repro --dry --force --single-item $s >> /tmp/screens/cmds.txt 2>&1 || true; done
rm -f artifacts/models/stl_sft.pt artifacts/models/logic_vla.pt
grep -c '^>' /tmp/screens/cmds.txt
python - <<'PY'
import pyarrow.compute as pc, pyarrow.parquet as pq
e = pq.read_table("artifacts/curate/eval_entries.parquet")
s = e.filter(pc.equal(e["split"], "seen"))
pq.write_table(s, "/tmp/screens/seen_entries.parquet")
print(e.num_rows, "entries;", s.num_rows, "seen")
PY
OUT=/tmp/screens/base
mkdir -p $OUT
c=$(grep -A1 "Running stage 'eval@base'" /tmp/screens/cmds.txt | grep '^>' | sed 's/^> //' | sed "s#--entries [^ ]*#--entries /tmp/screens/seen_entries.parquet#; s#--rollouts [^ ]*#--rollouts /tmp/screens/base_seen_rollouts.parquet#; s#--swapped [^ ]*#--swapped $OUT/swapped_base.parquet#; s#--summary [^ ]*#--summary $OUT/summary_base.json#")
eval "$c" > $OUT/eval_base.log 2>&1
python -c "import json; s=json.load(open('$OUT/summary_base.json'))['seen']; print('base seen', s['nl_task'], s['stl_sat'], s['collision'])"
