#!/bin/bash
# eighth sitting, chain 2: sibling-split curate on the narrow branches, then the wide branches (rendered here)
set -eo pipefail
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/s45/src PREFECT_HOME=/tmp/s45/.prefect
while pgrep -f "br_chain1.sh" > /dev/null; do sleep 10; done
date
A=/tmp/s45/artifacts
# the narrow branches' data as one variant folder; artifacts/{crate,monitor,curate,render} become links
if [ ! -L $A/crate ]; then
  mkdir -p /tmp/g44/br2data
  for d in crate monitor curate render; do mv $A/$d /tmp/g44/br2data/$d; done
fi
use() { for d in crate monitor curate render; do rm -f $A/$d; ln -s $1/$d $A/$d; done; }
# narrow branches with the split-preferring curate
mkdir -p /tmp/g44/br2_split/var
for d in crate monitor render; do ln -sfn /tmp/g44/br2data/$d /tmp/g44/br2_split/var/$d; done
ln -sfn /tmp/g44/br2_split/curate /tmp/g44/br2_split/var/curate
use /tmp/g44/br2_split/var
WORK=/tmp/s45 /tmp/g44/ms.sh br2_split_lz /tmp/g44/ov8/br2_split_lz.yaml "1 2 3"
date
# wide branches: render them, then the split curate on them
cd /tmp/s45
python pipeline/render.py --trajectories /tmp/g44/br2_wide/crate/trajectories.parquet --mjcf artifacts/scenes/mjcf --frames /tmp/g44/br2_wide/render > /tmp/g44/br2_wide/render.log 2>&1
date
use /tmp/g44/br2_wide
WORK=/tmp/s45 /tmp/g44/ms.sh br2_wide_split_lz /tmp/g44/ov8/br2_wide_split_lz.yaml "1 2 3"
date
