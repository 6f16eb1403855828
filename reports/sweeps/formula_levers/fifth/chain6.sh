#!/bin/bash
source /tmp/screens/env.sh
export PYTHONPATH=/tmp/screen/src PREFECT_HOME=/tmp/screen/.prefect
cd /tmp/screen
date; lvla diagnose policy stl_sft --split seen --parts probe > /tmp/screens/sft05/probe_stl_sft.log 2>&1; date
SFT_FROM=sft05 KEEP_SNAPSHOTS=1 SKIP_SUPERVISION=1 bash /tmp/screens/screen.sh s2strong /tmp/screens/ov/s2strong.yaml logic; date
