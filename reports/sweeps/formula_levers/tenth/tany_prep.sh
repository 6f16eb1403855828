#!/bin/bash
# after tgt_crate.py (PLANNER=targeted_any) wrote /tmp/g48/tany/var/{crate,monitor}: curate (split), render, main-schema copy, tree /tmp/s48c
set -eo pipefail
source /tmp/screens/env.sh
V=/tmp/g48/tany/var; E=/work/main/reports/sweeps/formula_levers/eighth
while pgrep -f "tgt_crate.py" > /dev/null; do sleep 10; done
cd /tmp/s45; export PYTHONPATH=/tmp/s45/src PREFECT_HOME=/tmp/s45/.prefect
DATA=$V python $E/curate_alt.py $E/overlays/br2_split.yaml $V > /tmp/g48/tany/curate.log 2>&1
python pipeline/render.py --trajectories $V/crate/trajectories.parquet --mjcf artifacts/scenes/mjcf --frames $V/render > /tmp/g48/tany/render.log 2>&1
python - <<'PY'
import pyarrow.parquet as pq, pathlib
t = pq.read_table("/tmp/g48/tany/var/crate/trajectories.parquet")
t = t.drop([c for c in ("branch", "branch_time") if c in t.column_names])
p = pathlib.Path("/tmp/g48/tany/main/crate"); p.mkdir(parents=True, exist_ok=True)
pq.write_table(t, p / "trajectories.parquet")
PY
cd /work/main; git worktree add -f /tmp/s48c HEAD > /dev/null 2>&1 || true
cd /tmp/s48c; mkdir -p artifacts/models
for d in formulas scenes; do ln -sfn /tmp/s44/artifacts/$d artifacts/$d; done
ln -sfn /tmp/g48/tany/main/crate artifacts/crate
for d in curate monitor render; do ln -sfn $V/$d artifacts/$d; done
cp /tmp/s44/artifacts/models/{base.pt,stl_encoder.pt} artifacts/models/
cd /tmp/s45; export PYTHONPATH=/tmp/s45/src; lvla diagnose supervision --trajectories $V/crate/trajectories.parquet --demos $V/curate/demos.parquet --pairs $V/curate/pairs.parquet > /tmp/g48/tany/supervision.txt 2>&1 || echo "supervision failed"
echo prep done
