#!/bin/bash
export WORK=/tmp/s48m DECIDED_WEIGHT=20 FAMILY_CRATE=/tmp/g48/tany/var/crate/trajectories.parquet
/tmp/g44/ms.sh m48_tany_mon_dw20 /tmp/g47/ov/mon.yaml "1 2 3"
/tmp/g44/ms.sh m48_tany_mon_lz_dw20 /tmp/g47/ov/mon_lz.yaml "1 2 3"
