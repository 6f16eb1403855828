#!/bin/bash
# seventh sitting: STL-SFT with the paper's LoRA ranks (16 prefix / 32 expert), three seeds each, Seen only
set -eo pipefail
while pgrep -f maketest9.sh > /dev/null; do sleep 15; done
date
WORK=/tmp/s44 /tmp/g44/ms.sh lora /tmp/g44/ov7/lora.yaml "1 2 3"
date
WORK=/tmp/s44 /tmp/g44/ms.sh lora_zero /tmp/g44/ov7/lora_zero.yaml "1 2 3"
date
WORK=/tmp/s44 /tmp/g44/ms.sh lora_zero_lr1e3 /tmp/g44/ov7/lora_zero_lr1e3.yaml "1 2 3"
date
