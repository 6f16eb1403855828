#!/bin/bash
HERE=$(cd "$(dirname "$0")" && pwd)  # this folder, before any cd
# after chain2: the pad and inner_scale 0.25 (/tmp/s49q: crate.inner_min_width 0.15, inner_scale 0.25)
while pgrep -f "chain2.sh" > /dev/null; do sleep 20; done
"$HERE"/newdata.sh /tmp/s49q /tmp/g49/scale25
