#!/bin/bash
# usage: [SFT_FROM=name] [KEEP_SNAPSHOTS=1] [SKIP_SUPERVISION=1] screen.sh NAME OVERLAY|- [logic]   (runs in /tmp/screen; Seen only; base.pt must be checked out)
set -eo pipefail
NAME=$1; OVERLAY=$2; LOGIC=$3
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen/src PREFECT_HOME=/tmp/screen/.prefect
cd /tmp/screen
OUT=/tmp/screens/$NAME; mkdir -p $OUT
cp params.yaml $OUT/params.orig.yaml
trap 'cp $OUT/params.orig.yaml /tmp/screen/params.yaml' EXIT
start=$(date +%s)
[ "$OVERLAY" != - ] && lvla params apply $OVERLAY
cp params.yaml $OUT/params.used.yaml
cmd() { grep -A1 "Running stage '$1'" /tmp/screens/cmds.txt | grep '^>' | sed 's/^> //'; }
eval "$(cmd curate)" > $OUT/curate.log 2>&1
[ -n "$SKIP_SUPERVISION" ] || timeout 240 lvla diagnose supervision --out $OUT > $OUT/supervision.log 2>&1 || echo "supervision: rc $?" >> $OUT/supervision.log
methods="stl_sft"; [ "$LOGIC" = logic ] && methods="stl_sft logic_vla"
for m in $methods; do
  if [ "$m" = stl_sft ] && [ -n "$SFT_FROM" ]; then  # reuse a screen's Stage 1 (same overlay for it)
    cp /tmp/screens/$SFT_FROM/stl_sft.pt artifacts/models/stl_sft.pt
    for f in summary_stl_sft.json rollouts_stl_sft.parquet swapped_stl_sft.parquet probe_stl_sft.log; do cp /tmp/screens/$SFT_FROM/$f $OUT/; done
    continue
  fi
  rm -f artifacts/train_state/$m.pt
  eval "$(cmd train@$m | sed "s#--metrics [^ ]*#--metrics $OUT/train_$m.json#; s#--history [^ ]*#--history $OUT/train_$m.csv#")" > $OUT/train_$m.log 2>&1
  c=$(cmd eval@$m | sed "s#--entries [^ ]*#--entries /tmp/screens/seen_entries.parquet#; s#--rollouts [^ ]*#--rollouts $OUT/rollouts_$m.parquet#; s#--swapped [^ ]*#--swapped $OUT/swapped_$m.parquet#; s#--summary [^ ]*#--summary $OUT/summary_$m.json#")
  :
  eval "$c" > $OUT/eval_$m.log 2>&1
  lvla diagnose policy $m --split seen --parts probe > $OUT/probe_$m.log 2>&1 || true
  cp artifacts/models/$m.pt $OUT/$m.pt
  # KEEP_SNAPSHOTS=1 (the third sitting's screens) keeps the method's snapshots for curve2.sh
  if [ -n "$KEEP_SNAPSHOTS" ]; then rm -rf $OUT/snapshots_$m; cp -r artifacts/snapshots/$m $OUT/snapshots_$m; fi
done
echo "wall $(( $(date +%s) - start )) s" > $OUT/wall.log
