#!/bin/bash
# seventh sitting, third part: the same with shared starts (8 at weight 3, the second sitting's), three seeds
set -eo pipefail
while pgrep -f lora_chain2.sh > /dev/null; do sleep 10; done
date
WORK=/tmp/s44 /tmp/g44/ms.sh lora_ss /tmp/g44/ov7/lora_zero_lr1e3_s2000_ss8w3.yaml "1 2 3"
date
