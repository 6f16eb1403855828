#!/bin/bash
while pgrep -f chain3.sh > /dev/null; do sleep 10; done
export WORK=/tmp/s47
/tmp/g44/ml.sh m47_mon_strong m47_mon /tmp/g47/ov/mon_strong.yaml "1"
/tmp/g44/ms.sh m47_def - "1"
/tmp/g44/ml.sh m47_strong m47_def /tmp/g47/ov/strong.yaml "1"
/tmp/g44/ml.sh m47_mon_strong m47_mon /tmp/g47/ov/mon_strong.yaml "2 3"
/tmp/g44/ms.sh m47_def - "2 3"
/tmp/g44/ml.sh m47_strong m47_def /tmp/g47/ov/strong.yaml "2 3"
/tmp/g44/ml.sh m47_mon_logic m47_mon /tmp/g47/ov/mon.yaml "1 2 3"
