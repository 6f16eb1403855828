#!/bin/bash
# usage: curve2.sh NAME METHOD: fly every snapshot of a `KEEP_SNAPSHOTS=1 screen.sh` screen on Seen (with the swapped twins)
set -eo pipefail
NAME=$1; M=$2
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen/src PREFECT_HOME=/tmp/screen/.prefect
cd /tmp/screen
OUT=/tmp/screens/$NAME
cmd() { grep -A1 "Running stage '$1'" /tmp/screens/cmds.txt | grep '^>' | sed 's/^> //'; }
for snap in $OUT/snapshots_$M/step_*.pt; do
  k=$(basename $snap .pt)
  c=$(cmd eval@$M | sed "s#--checkpoint [^ ]*#--checkpoint $snap#; s#--entries [^ ]*#--entries /tmp/screens/seen_entries.parquet#; s#--rollouts [^ ]*#--rollouts $OUT/curve_${k}_rollouts.parquet#; s#--swapped [^ ]*#--swapped $OUT/curve_${k}_swapped.parquet#; s#--summary [^ ]*#--summary $OUT/curve_${k}_summary.json#")
  eval "$c" > $OUT/curve_${k}_eval.log 2>&1
done
