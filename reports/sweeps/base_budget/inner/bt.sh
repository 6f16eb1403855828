#!/bin/bash
# usage: bt.sh NAME "PY_EDIT" : train the base's second phase from base_scratch.pt with params edited by PY_EDIT
# (python code on string p = params.yaml text), then eval final + snapshots on the big Seen set
set -eo pipefail
NAME=$1; EDIT=$2
source /tmp/screens/env.sh
W=/tmp/s49; export PYTHONPATH=$W/src PREFECT_HOME=$W/.prefect
cd $W; OUT=/tmp/g49/$NAME; mkdir -p $OUT
cp /tmp/params.s49.orig.yaml params.yaml
trap "cp /tmp/params.s49.orig.yaml $W/params.yaml" EXIT
python -c "p=open('params.yaml').read(); $EDIT; open('params.yaml','w').write(p)"
diff /tmp/params.s49.orig.yaml params.yaml > $OUT/params.diff || true
rm -rf artifacts/train_state/$NAME.pt $OUT/snap
start=$(date +%s)
python pipeline/train.py base --frames artifacts/render --trajectories artifacts/crate/trajectories.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --bank artifacts/formulas/bank.parquet --data artifacts/crate/trajectories.parquet --init artifacts/models/base_scratch.pt --stl-encoder artifacts/crate/trajectories.parquet --encoder artifacts/models/stl_encoder.pt --checkpoint artifacts/models/base.pt --snapshots $OUT/snap --metrics $OUT/train.json --history $OUT/train.csv --state $OUT/state.pt > $OUT/train.log 2>&1
echo "train $(( $(date +%s) - start )) s" > $OUT/wall.log
mv artifacts/models/base.pt $OUT/base.pt; cp /work/main/artifacts/models/base.pt artifacts/models/base.pt
cp /tmp/params.s49.orig.yaml params.yaml
/tmp/g49/ev.sh $OUT/base.pt $OUT/final
for s in $(ls $OUT/snap | sort); do [ -n "$SNAPS" ] && /tmp/g49/ev.sh $OUT/snap/$s $OUT/ev_$s; done
echo "all $(( $(date +%s) - start )) s" >> $OUT/wall.log
