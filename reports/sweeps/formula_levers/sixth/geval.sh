#!/bin/bash
# usage: geval.sh NAME METHOD GUIDANCE [CKPT]   (eval-only on the 72 Seen rollouts + swapped twins, in /work/main)
set -eo pipefail
NAME=$1; M=$2; W=$3; CKPT=${4:-artifacts/models/$M.pt}
source /tmp/screens/env.sh
cd /work/main
OUT=/tmp/g44/$NAME; mkdir -p $OUT
cp params.yaml $OUT/params.orig.yaml
trap 'cp $OUT/params.orig.yaml /work/main/params.yaml' EXIT
sed -i "s/^  guidance: [0-9.]*/  guidance: $W/" params.yaml
grep "^  guidance" params.yaml
start=$(date +%s)
python pipeline/eval.py $M --checkpoint $CKPT --entries /tmp/screens/seen_entries.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --mjcf artifacts/scenes/mjcf --bank artifacts/formulas/bank.parquet --rollouts $OUT/rollouts_$M.parquet --swapped $OUT/swapped_$M.parquet --summary $OUT/summary_$M.json > $OUT/eval_$M.log 2>&1
echo "wall $(( $(date +%s) - start )) s" | tee $OUT/wall.log
