#!/bin/bash
# usage: WORK=/tmp/s44 ENTRIES=... ms.sh NAME OVERLAY|- "K1 K2 K3"  : STL-SFT at training seeds K (1: stl_sft, k: stl_sft_seedk replicas) with OVERLAY, Seen eval at w=1
set -eo pipefail
NAME=$1; OVERLAY=$2; KS=$3
WORK=${WORK:-/tmp/s44}; ENTRIES=${ENTRIES:-/tmp/screens/seen_entries.parquet}
source /tmp/screens/env.sh
export PYTHONPATH=$WORK/src PREFECT_HOME=$WORK/.prefect
cd $WORK
OUT=/tmp/g44/$NAME; mkdir -p $OUT
cp params.yaml $OUT/params.orig.yaml
trap "cp $OUT/params.orig.yaml $WORK/params.yaml" EXIT
lvla params apply profiles/seeds.yaml > /dev/null
[ "$OVERLAY" != - ] && lvla params apply $OVERLAY
cp params.yaml $OUT/params.used.yaml
cmd() { grep -A1 "Running stage '$1'" /tmp/screens/cmds.txt | grep '^>' | sed 's/^> //'; }
for K in $KS; do
  M=stl_sft; [ "$K" != 1 ] && M=stl_sft_seed$K
  D=$OUT/seed$K; mkdir -p $D
  start=$(date +%s)
  if [ -z "$EVAL_ONLY" ]; then
  rm -f artifacts/train_state/$M.pt
  c=$(cmd train@stl_sft | sed "s#pipeline/train.py stl_sft#pipeline/train.py $M#; s#models/stl_sft.pt#models/$M.pt#; s#snapshots/stl_sft#snapshots/$M#; s#train_state/stl_sft.pt#train_state/$M.pt#; s#--metrics [^ ]*#--metrics $D/train.json#; s#--history [^ ]*#--history $D/train.csv#")
  eval "$c" > $D/train.log 2>&1
  cp artifacts/models/$M.pt $D/stl_sft.pt
  fi
  c=$(cmd eval@stl_sft | sed "s#eval.py stl_sft#eval.py $M#; s#--checkpoint [^ ]*#--checkpoint $D/stl_sft.pt#; s#--entries [^ ]*#--entries $ENTRIES#; s#--rollouts [^ ]*#--rollouts $D/rollouts_stl_sft.parquet#; s#--swapped [^ ]*#--swapped $D/swapped_stl_sft.parquet#; s#--summary [^ ]*#--summary $D/summary_stl_sft.json#")
  eval "$c" > $D/eval.log 2>&1
  echo "wall $(( $(date +%s) - start )) s" > $D/wall.log
done
