#!/bin/bash
# whole chain on the paper's 50 demonstrations per task: encoder + base retrained, then STL-SFT and Logic-VLA at seeds 1-3, Seen only
set -eo pipefail
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen2/src PREFECT_HOME=/tmp/screen2/.prefect
cd /tmp/screen2
date
dvc repro train@base > /tmp/g44/md2_repro.log 2>&1
date
O=/tmp/g44/md2_base; mkdir -p $O
python pipeline/eval.py base --checkpoint artifacts/models/base.pt --entries /tmp/g44/md_seen_entries.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --mjcf artifacts/scenes/mjcf --bank artifacts/formulas/bank.parquet --rollouts $O/rollouts_base.parquet --swapped $O/swapped_base.parquet --summary $O/summary_base.json > $O/eval.log 2>&1
cp artifacts/models/base.pt $O/
date
WORK=/tmp/screen2 ENTRIES=/tmp/g44/md_seen_entries.parquet /tmp/g44/ms.sh md2 "-" "1 2 3"
date
WORK=/tmp/screen2 ENTRIES=/tmp/g44/md_seen_entries.parquet /tmp/g44/ml.sh md2_logic md2 - "1 2 3"
date
