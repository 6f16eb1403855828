#!/bin/bash
while pgrep -f chain2.sh > /dev/null; do sleep 10; done
cd /tmp/g48; ./syn.sh pc1_s15 pc1_s15 > pc1_s15.out 2>&1
