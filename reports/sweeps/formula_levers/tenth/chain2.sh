#!/bin/bash
while [ ! -f /tmp/g44/m48_tgt_mon_strong05/seed1/wall.log ] || pgrep -f tany_prep.sh > /dev/null; do sleep 10; done
pkill -f "ml.sh m48_tgt_mon_strong05"; sleep 2; pkill -f "pipeline/train.py logic_vla_seed2"; sleep 2
export WORK=/tmp/s48c
/tmp/g44/ms.sh m48_tany - "1 2 3"
/tmp/g44/ml.sh m48_tany_logic05 m48_tany /tmp/g48/ov_wg05.yaml "1 2 3"
/tmp/g44/ms.sh m48_tany_lz /tmp/g47/ov/lz.yaml "1 2 3"
/tmp/g44/ml.sh m48_tany_strong05 m48_tany /tmp/g48/ov_strong_wg05.yaml "1"
