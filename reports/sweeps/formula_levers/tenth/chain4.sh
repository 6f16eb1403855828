#!/bin/bash
while pgrep -f chain3.sh > /dev/null; do sleep 10; done
WORK=/tmp/s48c /tmp/g44/ms.sh m48_tany_s2000 /tmp/g48/ov_s2000.yaml "1"
