#!/bin/bash
# shared-start CRATE screen: data chain + base in /tmp/screen2, then base + STL-SFT on its Seen entries
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen2/src PREFECT_HOME=/tmp/screen2/.prefect
while pgrep -f chain7.sh > /dev/null; do sleep 10; done
cd /tmp/screen2
date; start=$(date +%s)
dvc repro train@base > /tmp/screens/cs4_repro.log 2>&1; echo "repro rc $? $(( $(date +%s) - start )) s"
date
