#!/bin/bash
# eighth sitting, chain 7: φ-decided samples drawn 50 × (≈ 88 % of draws), LoRA with a random W_p (three seeds) and a zero one (seed 1)
set -o pipefail
while pgrep -f "pytest -q --durations=15" > /dev/null; do sleep 10; done
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2_split_l_dw50 /tmp/g44/ov8/br2_split_l_dw50.yaml "1 2 3"
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2_split_lz_dw50 /tmp/g44/ov8/br2_split_lz_dw50.yaml "1"
date
