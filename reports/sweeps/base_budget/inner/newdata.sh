#!/bin/bash
HERE=$(cd "$(dirname "$0")" && pwd)  # this folder, before any cd
# usage: newdata.sh TREE OUT : crate and render rerun in worktree TREE (its crate params), then phase2.sh on them
set -x
TREE=$1; OUT=$2; mkdir -p $OUT
source /tmp/screens/env.sh
cd $TREE; export PYTHONPATH=$TREE/src PREFECT_HOME=/tmp/s49/.prefect
(time python pipeline/crate.py --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --trajectories artifacts/crate/trajectories.parquet --summary artifacts/crate/summary.json) > $OUT/crate.log 2>&1
(time python pipeline/render.py --trajectories artifacts/crate/trajectories.parquet --mjcf artifacts/scenes/mjcf --frames artifacts/render) > $OUT/render.log 2>&1
"$HERE"/phase2.sh $TREE $OUT
