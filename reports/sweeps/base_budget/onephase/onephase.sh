#!/bin/bash
# One-phase base: base_scratch's cosine over both phases' samples (7000x64 + 2500x32 = 8250x64), Seen eval.
set -eo pipefail
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen/src PREFECT_HOME=/tmp/screen/.prefect
cd /tmp/screen
OUT=/tmp/screens/onephase
cp params.yaml $OUT/params.orig.yaml
cp artifacts/models/base_scratch.pt $OUT/base_scratch.orig.pt
trap 'cp $OUT/params.orig.yaml /tmp/screen/params.yaml; cp $OUT/base_scratch.orig.pt artifacts/models/base_scratch.pt' EXIT
start=$(date +%s)
lvla params apply /tmp/screens/onephase.yaml
cp params.yaml $OUT/params.used.yaml
cmd() { grep -A1 "Running stage '$1'" /tmp/screens/cmds.base.txt | grep '^>' | sed 's/^> //'; }
rm -f artifacts/train_state/base_scratch.pt
eval "$(cmd train@base_scratch | sed "s#--metrics [^ ]*#--metrics $OUT/train.json#; s#--history [^ ]*#--history $OUT/train.csv#; s#--snapshots [^ ]*#--snapshots $OUT/snapshots#")" > $OUT/train.log 2>&1
cp artifacts/models/base_scratch.pt $OUT/base_onephase.pt
c=$(cmd eval@base_scratch | sed "s#--entries [^ ]*#--entries /tmp/screens/seen_entries.parquet#; s#--rollouts [^ ]*#--rollouts $OUT/rollouts.parquet#; s#--swapped [^ ]*#--swapped $OUT/swapped.parquet#; s#--summary [^ ]*#--summary $OUT/summary.json#")
eval "$c" > $OUT/eval.log 2>&1
echo "wall $(( $(date +%s) - start )) s" > $OUT/wall.log
