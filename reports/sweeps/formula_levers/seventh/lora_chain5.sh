#!/bin/bash
# seventh sitting, fifth part: LoRA + zero W_p, lr 1e-3, 2000 steps, shared starts 8 at weight 8 (75 % of draws shared), three seeds
set -eo pipefail
while pgrep -f "pytest -q -p no:cacheprovider" > /dev/null; do sleep 10; done
date
WORK=/tmp/s44 /tmp/g44/ms.sh lora_ssw8 /tmp/g44/ov7/lora_zero_lr1e3_s2000_ss8w8.yaml "1 2 3"
date
