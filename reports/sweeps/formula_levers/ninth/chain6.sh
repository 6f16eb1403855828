#!/bin/bash
while pgrep -f "pipeline/render.py" > /dev/null; do sleep 5; done
export WORK=/tmp/s47c
/tmp/g44/ms.sh m47_tgt - "1 2 3"
/tmp/g44/ms.sh m47_tgt_lz /tmp/g47/ov/lz.yaml "1 2 3"
