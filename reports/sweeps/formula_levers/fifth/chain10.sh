#!/bin/bash
while pgrep -f chain9.sh > /dev/null; do sleep 10; done
SFT_FROM=sft05 SKIP_SUPERVISION=1 bash /tmp/screens/screen.sh c48s2 /tmp/screens/ov/c48s2.yaml logic; date
