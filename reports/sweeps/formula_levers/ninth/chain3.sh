#!/bin/bash
export WORK=/tmp/s47b
/tmp/g44/ms.sh m47_br_mon_lz /tmp/g47/ov/mon_lz.yaml "1 2 3"
/tmp/g44/ms.sh m47_br_mon /tmp/g47/ov/mon.yaml "1 2 3"
