#!/bin/bash
# After the screens, in the run's clone $H: the no-op bench, CRATE rerun on this host (is it deterministic here?),
# then the three-seed profile (profiles/seeds.yaml) on the run's cache; params.yaml and dvc.lock restored after.
set -eo pipefail
T="$(cd "$(dirname "$0")" && pwd)"
source $T/env.sh
cd $H
lvla bench noop > $G/noop.txt 2>&1; tail -3 $G/noop.txt
mkdir -p $G/crate2
python pipeline/crate.py --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet \
  --trajectories $G/crate2/trajectories.parquet --summary $G/crate2/summary.json > $G/crate2/log 2>&1 || tail -5 $G/crate2/log
md5sum artifacts/crate/trajectories.parquet $G/crate2/trajectories.parquet | tee $G/crate2/md5.txt
cp params.yaml dvc.lock $G/
trap 'cp $G/params.yaml $G/dvc.lock $H/' EXIT
lvla params apply profiles/seeds.yaml
dvc repro > $G/seeds_repro.log 2>&1
lvla seeds stl_sft logic_vla --out $G/seeds.md > /dev/null
cp -r reports $G/seeds_reports
echo seeds done
