#!/bin/bash
# usage: ev.sh CKPT OUTDIR [ENTRIES] : closed-loop eval of a base-like checkpoint on the big Seen set, from /tmp/s49
set -eo pipefail
source /tmp/screens/env.sh
export PYTHONPATH=${WORK:-/tmp/s49}/src PREFECT_HOME=/tmp/s49/.prefect
cd ${WORK:-/tmp/s49}
E=${3:-/tmp/s49/big/seen96.parquet}; D=$2; mkdir -p $D
python pipeline/eval.py base --checkpoint $1 --entries $E --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --mjcf artifacts/scenes/mjcf --bank artifacts/formulas/bank.parquet --rollouts $D/rollouts.parquet --swapped $D/swapped.parquet --summary $D/summary.json > $D/eval.log 2>&1
