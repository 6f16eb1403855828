#!/bin/bash
# eighth sitting: STL-SFT on the branched D⁺ (crate.branches.per_trajectory 2), from the run's base, seeds 1-3
set -eo pipefail
while pgrep -f "pipeline/render.py" > /dev/null; do sleep 10; done
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2 /tmp/g44/ov8/br2.yaml "1 2 3"
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2_lora_zero /tmp/g44/ov8/br2_lora_zero.yaml "1 2 3"
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2_lora /tmp/g44/ov8/br2_lora.yaml "1 2 3"
date
