#!/bin/bash
while pgrep -f curve2.sh > /dev/null; do sleep 10; done
SFT_FROM=ss8w3s2000n05 KEEP_SNAPSHOTS=1 SKIP_SUPERVISION=1 bash /tmp/screens/screen.sh ss_s2strong /tmp/screens/ov/ss_s2strong.yaml logic; date
