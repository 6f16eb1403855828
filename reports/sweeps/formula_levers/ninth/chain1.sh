#!/bin/bash
export WORK=/tmp/s47
/tmp/g44/ms.sh m47_mon_lz /tmp/g47/ov/mon_lz.yaml "2 3"
/tmp/g44/ms.sh m47_mon /tmp/g47/ov/mon.yaml "1"
