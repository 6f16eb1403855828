#!/bin/bash
# after p2s5000: pad-fix crate + render in /tmp/s49p, phase-2 from the run's base_scratch on the new D, eval on seen96
set -x
while pgrep -f "bt.sh p2s5000" > /dev/null; do sleep 20; done
source /tmp/screens/env.sh
cd /tmp/s49p; export PYTHONPATH=/tmp/s49p/src PREFECT_HOME=/tmp/s49/.prefect
mkdir -p /tmp/g49/pad
(time python pipeline/crate.py --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --trajectories artifacts/crate/trajectories.parquet --summary artifacts/crate/summary.json) > /tmp/g49/pad/crate.log 2>&1
(time python pipeline/render.py --trajectories artifacts/crate/trajectories.parquet --mjcf artifacts/scenes/mjcf --frames artifacts/render) > /tmp/g49/pad/render.log 2>&1
OUT=/tmp/g49/pad
python pipeline/train.py base --frames artifacts/render --trajectories artifacts/crate/trajectories.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --bank artifacts/formulas/bank.parquet --data artifacts/crate/trajectories.parquet --init artifacts/models/base_scratch.pt --stl-encoder artifacts/crate/trajectories.parquet --encoder artifacts/models/stl_encoder.pt --checkpoint artifacts/models/base.pt --snapshots $OUT/snap --metrics $OUT/train.json --history $OUT/train.csv --state $OUT/state.pt > $OUT/train.log 2>&1
cp artifacts/models/base.pt $OUT/base.pt
WORK=/tmp/s49p /tmp/g49/ev.sh $OUT/base.pt $OUT/final
