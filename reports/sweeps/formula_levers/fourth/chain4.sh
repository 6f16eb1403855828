#!/bin/bash
while pgrep -f chain3.sh > /dev/null; do sleep 10; done
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen/src PREFECT_HOME=/tmp/screen/.prefect
cd /tmp/screen
mkdir -p /tmp/screens/noise_m10
lvla diagnose policy stl_sft --checkpoint /tmp/screens/m10/stl_sft.pt --parts closed --split seen --variants noise=0.5,noise=0 --entries-file /tmp/screens/seen_entries.parquet --out /tmp/screens/noise_m10 > /tmp/screens/noise_m10/log.txt 2>&1
