#!/bin/bash
# seventh sitting, fourth part: Logic-VLA (default Stage 2) with the paper's LoRA ranks, from the `lora` STL-SFT of each seed
set -eo pipefail
while pgrep -f lora_chain3.sh > /dev/null; do sleep 10; done
date
WORK=/tmp/s44 /tmp/g44/ml.sh lora_logic lora /tmp/g44/ov7/lora.yaml "1 2 3"
date
