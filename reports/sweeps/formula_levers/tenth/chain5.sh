#!/bin/bash
while pgrep -f chain4.sh > /dev/null; do sleep 10; done
cd /tmp/g48; ./syn.sh pc1_s50 pc1_s50 > pc1_s50.out 2>&1
./syn.sh pc1_s15_s2000 pc1_s15 /tmp/g48/ov_s2000.yaml > pc1_s15_s2000.out 2>&1
