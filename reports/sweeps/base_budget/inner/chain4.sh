#!/bin/bash
# scale25 data (s49q), phase 2 at 5000 steps from the run's base_scratch, eval on seen96
set -x
source /tmp/screens/env.sh
cd /tmp/s49q; export PYTHONPATH=/tmp/s49q/src PREFECT_HOME=/tmp/s49/.prefect
OUT=/tmp/g49/scale25_s5000; mkdir -p $OUT
cp params.yaml $OUT/params.orig.yaml
sed -i 's/encoder: pretrained, steps: 2500, smooth_weight: 0.0, init_artifact: artifacts\/models\/base_scratch.pt/encoder: pretrained, steps: 5000, smooth_weight: 0.0, init_artifact: artifacts\/models\/base_scratch.pt/' params.yaml
diff $OUT/params.orig.yaml params.yaml > $OUT/params.diff
python pipeline/train.py base --frames artifacts/render --trajectories artifacts/crate/trajectories.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --bank artifacts/formulas/bank.parquet --data artifacts/crate/trajectories.parquet --init artifacts/models/base_scratch.pt --stl-encoder artifacts/crate/trajectories.parquet --encoder artifacts/models/stl_encoder.pt --checkpoint artifacts/models/base.pt --snapshots $OUT/snap --metrics $OUT/train.json --history $OUT/train.csv --state $OUT/state.pt > $OUT/train.log 2>&1
cp $OUT/params.orig.yaml params.yaml
cp artifacts/models/base.pt $OUT/base.pt
WORK=/tmp/s49q /tmp/g49/ev.sh $OUT/base.pt $OUT/final
