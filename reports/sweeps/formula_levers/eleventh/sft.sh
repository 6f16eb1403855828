#!/bin/bash
# usage: sft.sh NAME 'OPTIM' : Stage 1 (stl_sft) from the run's base with optim {OPTIM}, flown on the 96x4 Seen set
INIT=artifacts/models/base.pt DATA=artifacts/curate/demos.parquet ENC=artifacts/models/stl_encoder.pt exec /tmp/g50/tr.sh $1 "$2" stl_sft
