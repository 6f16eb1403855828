#!/bin/bash
# eighth sitting, chain 6: E_STL(φ) whitened before W_p (LoRA, zero W_p, 400 steps) on the sibling-split branches
set -o pipefail
while pgrep -f "br_chain5.sh" > /dev/null; do sleep 10; done
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2_split_lz_white /tmp/g44/ov8/br2_split_lz_white.yaml "1 2 3"
date
