#!/bin/bash
# usage: seedscreen.sh K "W1 W2"  : train stl_sft_seedK (profiles/seeds.yaml replica, default recipe) in /tmp/s44, eval Seen at each w
set -eo pipefail
K=$1; WS=$2; M=stl_sft_seed$K
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/s44/src PREFECT_HOME=/tmp/s44/.prefect
cd /tmp/s44
OUT=/tmp/g44/seed$K; mkdir -p $OUT
cp params.yaml $OUT/params.orig.yaml
trap 'cp $OUT/params.orig.yaml /tmp/s44/params.yaml' EXIT
lvla params apply profiles/seeds.yaml
cmd() { grep -A1 "Running stage '$1'" /tmp/screens/cmds.txt | grep '^>' | sed 's/^> //'; }
start=$(date +%s)
rm -f artifacts/train_state/$M.pt
c=$(cmd train@stl_sft | sed "s#pipeline/train.py stl_sft#pipeline/train.py $M#; s#models/stl_sft.pt#models/$M.pt#; s#snapshots/stl_sft#snapshots/$M#; s#train_state/stl_sft.pt#train_state/$M.pt#; s#--metrics [^ ]*#--metrics $OUT/train.json#; s#--history [^ ]*#--history $OUT/train.csv#")
echo "$c" > $OUT/train_cmd.txt
eval "$c" > $OUT/train.log 2>&1
for W in $WS; do
  sed -i "s/^  guidance: [0-9.]*/  guidance: $W/" params.yaml
  D=$OUT/w$W; mkdir -p $D
  c=$(cmd eval@stl_sft | sed "s#eval.py stl_sft#eval.py $M#; s#models/stl_sft.pt#models/$M.pt#; s#--entries [^ ]*#--entries /tmp/screens/seen_entries.parquet#; s#--rollouts [^ ]*#--rollouts $D/rollouts_$M.parquet#; s#--swapped [^ ]*#--swapped $D/swapped_$M.parquet#; s#--summary [^ ]*#--summary $D/summary_$M.json#")
  eval "$c" > $D/eval.log 2>&1
done
echo "wall $(( $(date +%s) - start )) s" > $OUT/wall.log
