#!/bin/bash
# usage: tscreen.sh NAME OVERLAY METHOD "W1 W2 ..."  (in /tmp/s44: train METHOD with OVERLAY, then Seen eval at each guidance w)
set -eo pipefail
NAME=$1; OVERLAY=$2; M=$3; WS=$4
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/s44/src PREFECT_HOME=/tmp/s44/.prefect
cd /tmp/s44
OUT=/tmp/g44/$NAME; mkdir -p $OUT
cp params.yaml $OUT/params.orig.yaml
trap 'cp $OUT/params.orig.yaml /tmp/s44/params.yaml' EXIT
start=$(date +%s)
[ "$OVERLAY" != - ] && lvla params apply $OVERLAY
cp params.yaml $OUT/params.used.yaml
cmd() { grep -A1 "Running stage '$1'" /tmp/screens/cmds.txt | grep '^>' | sed 's/^> //'; }
if [ -z "$SKIP_TRAIN" ]; then
rm -f artifacts/train_state/$M.pt
eval "$(cmd train@$M | sed "s#--metrics [^ ]*#--metrics $OUT/train_$M.json#; s#--history [^ ]*#--history $OUT/train_$M.csv#")" > $OUT/train_$M.log 2>&1
cp artifacts/models/$M.pt $OUT/$M.pt
fi
echo "train $(( $(date +%s) - start )) s" > $OUT/wall.log
for W in $WS; do
  sed -i "s/^  guidance: [0-9.]*/  guidance: $W/" params.yaml
  D=$OUT/w$W; mkdir -p $D
  c=$(cmd eval@$M | sed "s#--entries [^ ]*#--entries /tmp/screens/seen_entries.parquet#; s#--rollouts [^ ]*#--rollouts $D/rollouts_$M.parquet#; s#--swapped [^ ]*#--swapped $D/swapped_$M.parquet#; s#--summary [^ ]*#--summary $D/summary_$M.json#")
  eval "$c" > $D/eval_$M.log 2>&1
done
echo "wall $(( $(date +%s) - start )) s" >> $OUT/wall.log
