#!/bin/bash
# seventh sitting, second part: LoRA + zero W_p at lr 1e-3 for 2000 steps (five times the default's), three seeds
set -eo pipefail
while pgrep -f lora_chain.sh > /dev/null; do sleep 10; done
date
WORK=/tmp/s44 /tmp/g44/ms.sh lora_zero_lr1e3_s2000 /tmp/g44/ov7/lora_zero_lr1e3_s2000.yaml "1 2 3"
date
