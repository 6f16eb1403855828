#!/bin/bash
while pgrep -f chain2.sh > /dev/null; do sleep 10; done
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen/src PREFECT_HOME=/tmp/screen/.prefect
cd /tmp/screen
mkdir -p /tmp/screens/noise_base
lvla diagnose policy base --parts closed --split seen --variants noise=0.5,noise=0 --entries-file /tmp/screens/seen_entries.parquet --out /tmp/screens/noise_base > /tmp/screens/noise_base/log.txt 2>&1
