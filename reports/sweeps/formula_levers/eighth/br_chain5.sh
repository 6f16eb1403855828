#!/bin/bash
# eighth sitting, chain 5: φ-decided samples weighted 8 (LoRA, zero W_p, 400 steps), then Stage 2's strong recipe on the sibling pairs
set -o pipefail
while pgrep -f "br_chain3.sh" > /dev/null; do sleep 10; done
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2_split_lz_dw8 /tmp/g44/ov8/br2_split_lz_dw8.yaml "1 2 3"
date
WORK=/tmp/s45 /tmp/g44/ml.sh br2_split_lz_logic_strong_g005 br2_split_lz /tmp/g44/ov8/br2_split_lz_logic_strong_g005.yaml "1"
date
