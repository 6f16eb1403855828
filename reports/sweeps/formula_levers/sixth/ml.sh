#!/bin/bash
# usage: WORK=... ENTRIES=... ml.sh NAME SFT_NAME OVERLAY|- "K1 K2 K3" : Logic-VLA (Stage 2) at training seeds K from SFT_NAME's seedK STL-SFT, Seen eval
set -eo pipefail
NAME=$1; SFT=$2; OVERLAY=$3; KS=$4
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
  M=logic_vla; [ "$K" != 1 ] && M=logic_vla_seed$K
  D=$OUT/seed$K; mkdir -p $D
  start=$(date +%s)
  rm -f artifacts/train_state/$M.pt
  I=stl_sft; [ "$K" != 1 ] && I=stl_sft_seed$K
  cp /tmp/g44/$SFT/seed$K/stl_sft.pt artifacts/models/$I.pt
  c=$(cmd train@logic_vla | sed "s#pipeline/train.py logic_vla#pipeline/train.py $M#; s#--init [^ ]*#--init artifacts/models/$I.pt#; s#models/logic_vla.pt#models/$M.pt#; s#snapshots/logic_vla#snapshots/$M#; s#train_state/logic_vla.pt#train_state/$M.pt#; s#--metrics [^ ]*#--metrics $D/train.json#; s#--history [^ ]*#--history $D/train.csv#")
  eval "$c" > $D/train.log 2>&1
  cp artifacts/models/$M.pt $D/logic_vla.pt
  c=$(cmd eval@logic_vla | sed "s#eval.py logic_vla#eval.py $M#; s#--checkpoint [^ ]*#--checkpoint $D/logic_vla.pt#; s#--entries [^ ]*#--entries $ENTRIES#; s#--rollouts [^ ]*#--rollouts $D/rollouts_logic_vla.parquet#; s#--swapped [^ ]*#--swapped $D/swapped_logic_vla.parquet#; s#--summary [^ ]*#--summary $D/summary_logic_vla.json#")
  eval "$c" > $D/eval.log 2>&1
  echo "wall $(( $(date +%s) - start )) s" > $D/wall.log
done
