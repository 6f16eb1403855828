#!/bin/bash
# usage: tr.sh NAME 'OPTIM' [KEY] : train Stage 2 (KEY, default logic_vla) from the run's stl_sft with
# optim {OPTIM} in /tmp/s50 (params restored after), then fly it on the 96x4 Seen set with swapped twins.
set -eo pipefail
NAME=$1; OPTIM=$2; KEY=${3:-logic_vla}
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/s50/src PREFECT_HOME=/tmp/s50/.prefect
cd /tmp/s50
D=/tmp/g50/$NAME; mkdir -p $D
cp params.yaml $D/params.orig.yaml
trap 'cp $D/params.orig.yaml /tmp/s50/params.yaml' EXIT
python - "$KEY" "$OPTIM" <<'PY'
import sys
key, optim = sys.argv[1], sys.argv[2]
s = open('params.yaml').read()
i = s.index(f"    {key}:\n")
j = s.index("optim: {", i)
k = s.index("}}", j)
s = s[:j] + "optim: {" + optim + "}}" + s[k + 2:]
open('params.yaml', 'w').write(s)
PY
cp params.yaml $D/params.used.yaml
lvla params check > /dev/null
INIT=${INIT:-artifacts/models/stl_sft.pt}; DATA=${DATA:-artifacts/curate/pairs.parquet}; ENC=${ENC:-artifacts/crate/trajectories.parquet}
python pipeline/train.py $KEY --frames artifacts/render --trajectories artifacts/crate/trajectories.parquet --envs artifacts/scenes/envs.parquet --tasks artifacts/scenes/tasks.parquet --bank artifacts/formulas/bank.parquet --data $DATA --init $INIT --stl-encoder $ENC --encoder artifacts/models/stl_encoder.pt --checkpoint artifacts/models/$KEY.pt --snapshots $D/snapshots --metrics $D/train.json --history $D/train.csv --state $D/state.pt > $D/train.log 2>&1
cp $D/params.orig.yaml params.yaml
cp artifacts/models/$KEY.pt $D/$KEY.pt
/tmp/g50/ev.sh $KEY $D/$KEY.pt $D/eval
