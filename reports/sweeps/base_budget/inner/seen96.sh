#!/bin/bash
# The screen's Seen set: curate with curate.entries.seen 96 and initial_states 4 into big/ (curate is
# prefix-stable, so its first 24 entries x 3 starts are the run's 72 Seen rollouts), then its Seen rows only.
set -eo pipefail
cp params.yaml /tmp/params.s49.orig.yaml
python -c "p=open('params.yaml').read(); p=p.replace('    seen: 24                 #','    seen: 96                 #',1).replace('    initial_states: 3        #','    initial_states: 4        #',1); open('params.yaml','w').write(p)"
mkdir -p big
python pipeline/curate.py --trajectories artifacts/crate/trajectories.parquet --envs artifacts/scenes/envs.parquet --robustness artifacts/monitor/robustness.parquet --bank artifacts/formulas/bank.parquet --groups big/groups.parquet --demos big/demos.parquet --pairs big/pairs.parquet --pretrain big/pretrain.parquet --entries big/eval_entries.parquet --stats big/stats.json
cp /tmp/params.s49.orig.yaml params.yaml
python -c "
import pyarrow.parquet as pq, pyarrow.compute as pc
t = pq.read_table('big/eval_entries.parquet'); pq.write_table(t.filter(pc.equal(t['split'], 'seen')), 'big/seen96.parquet')"
