#!/bin/bash
HERE=$(cd "$(dirname "$0")" && pwd)  # this folder, before any cd
# usage: phase2.sh TREE OUT : the base's second phase in worktree TREE (its params.yaml, its demonstrations) from the
# run's base_scratch.pt, the checkpoint copied to OUT, then flown on the Seen screen set (ev.sh)
set -x
TREE=$1; OUT=$2; mkdir -p $OUT
source /tmp/screens/env.sh
cd $TREE; export PYTHONPATH=$TREE/src PREFECT_HOME=/tmp/s49/.prefect
python pipeline/train.py base --frames artifacts/render --trajectories artifacts/crate/trajectories.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --bank artifacts/formulas/bank.parquet --data artifacts/crate/trajectories.parquet --init artifacts/models/base_scratch.pt --stl-encoder artifacts/crate/trajectories.parquet --encoder artifacts/models/stl_encoder.pt --checkpoint artifacts/models/base.pt --snapshots $OUT/snap --metrics $OUT/train.json --history $OUT/train.csv --state $OUT/state.pt > $OUT/train.log 2>&1
cp artifacts/models/base.pt $OUT/base.pt
WORK=$TREE "$HERE"/ev.sh $OUT/base.pt $OUT/final
