#!/bin/bash
# usage: syn.sh NAME KIND [OVERLAY]: STL-SFT (seed 1 = stl_sft) on synthetic φ-decided labels, then the probe
set -eo pipefail
NAME=$1; KIND=$2; OVERLAY=${3:--}
source /tmp/screens/env.sh
WORK=${WORK:-/tmp/s48}; cd $WORK; export PYTHONPATH=$WORK/src PREFECT_HOME=$WORK/.prefect
OUT=/tmp/g48/$NAME; mkdir -p $OUT
cp params.yaml $OUT/params.orig.yaml; trap "cp $OUT/params.orig.yaml $WORK/params.yaml" EXIT
[ "$OVERLAY" != - ] && lvla params apply $OVERLAY
S=/work/main/reports/sweeps/formula_levers/tenth/synth_phi.py
rm -f artifacts/train_state/stl_sft.pt
start=$(date +%s)
python $S train $KIND stl_sft --frames artifacts/render --trajectories artifacts/crate/trajectories.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --bank artifacts/formulas/bank.parquet --data artifacts/curate/demos.parquet --init artifacts/models/base.pt --stl-encoder artifacts/models/stl_encoder.pt --encoder artifacts/models/stl_encoder.pt --checkpoint artifacts/models/stl_sft.pt --snapshots $OUT/snapshots --metrics $OUT/train.json --history $OUT/train.csv --state artifacts/train_state/stl_sft.pt > $OUT/train.log 2>&1
cp artifacts/models/stl_sft.pt $OUT/stl_sft.pt; echo "train $(( $(date +%s) - start )) s" > $OUT/wall.log
python $S probe $KIND $OUT/stl_sft.pt artifacts/models/base.pt > $OUT/probe.txt 2>&1
cat $OUT/probe.txt
