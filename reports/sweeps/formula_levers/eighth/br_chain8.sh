#!/bin/bash
# eighth sitting, chain 8: the sixth sitting's largest-gap Stage-1 recipe (full fine-tuning at lr 3e-5) on the split branches
set -o pipefail
while pgrep -f "maketest12.sh" > /dev/null; do sleep 10; done
date
WORK=/tmp/s45 /tmp/g44/ms.sh br2_split_lr3e5 /tmp/g44/ov8/br2_split_lr3e5.yaml "1 2 3"
date
