#!/bin/bash
# usage: ev.sh METHOD CKPT OUTDIR [ENTRIES] : closed-loop eval (own + swapped φ) of CKPT under METHOD's settings,
# on the 96 x 4 Seen set ($G/big/seen96.parquet) unless ENTRIES names another entries table.
set -eo pipefail
source "$(dirname "$0")/env.sh"
cd $H
D=$3; mkdir -p $D
E=${4:-$G/big/seen96.parquet}
python pipeline/eval.py $1 --checkpoint $2 --entries $E --envs artifacts/scenes/envs.parquet \
  --tasks artifacts/scenes/tasks.parquet --mjcf artifacts/scenes/mjcf --bank artifacts/formulas/bank.parquet \
  --rollouts $D/rollouts.parquet --swapped $D/swapped.parquet --summary $D/summary.json > $D/eval.log 2>&1
tail -1 $D/eval.log
