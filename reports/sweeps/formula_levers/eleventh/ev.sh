#!/bin/bash
# usage: ev.sh METHOD CKPT OUTDIR : closed-loop eval (own + swapped φ) on the 96x4 Seen set, from /tmp/s50
set -eo pipefail
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/s50/src PREFECT_HOME=/tmp/s50/.prefect
cd /tmp/s50
D=$3; mkdir -p $D
python pipeline/eval.py $1 --checkpoint $2 --entries big/seen96.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --mjcf artifacts/scenes/mjcf --bank artifacts/formulas/bank.parquet --rollouts $D/rollouts.parquet --swapped $D/swapped.parquet --summary $D/summary.json > $D/eval.log 2>&1
