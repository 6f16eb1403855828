#!/bin/bash
# eighth sitting, chain 3: Stage 2 on the sibling pairs (window_gap 0.05 m: the shared flight), then long LoRA STL-SFT
set -eo pipefail
while pgrep -f "ms.sh br2_split_lz " > /dev/null; do sleep 10; done
date
WORK=/tmp/s45 /tmp/g44/ml.sh br2_split_lz_logic_g005 br2_split_lz /tmp/g44/ov8/br2_split_lz_logic_g005.yaml "1 2 3"
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2_split_l_lr1e3_s2000 /tmp/g44/ov8/br2_split_l_lr1e3_s2000.yaml "1"
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2_split_lz_lr1e3_s2000 /tmp/g44/ov8/br2_split_lz_lr1e3_s2000.yaml "1"
date
