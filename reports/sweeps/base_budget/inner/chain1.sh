#!/bin/bash
HERE=$(cd "$(dirname "$0")" && pwd)  # this folder, before any cd
# after p2s5000: the pad only (/tmp/s49p: crate.inner_min_width 0.15, inner_scale 0.5)
while pgrep -f "bt.sh p2s5000" > /dev/null; do sleep 20; done
"$HERE"/newdata.sh /tmp/s49p /tmp/g49/pad
