#!/bin/bash
while pgrep -f "ml.sh md_logic" >/dev/null; do sleep 5; done
WORK=/tmp/s44 /tmp/g44/ms.sh zero /tmp/g44/ov/zero.yaml "1 2 3"
