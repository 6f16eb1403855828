#!/bin/bash
HERE=$(cd "$(dirname "$0")" && pwd)  # this folder, before any cd
# the chosen row: chain3's demonstrations (/tmp/s49q), the second phase at 5000 steps
set -x
cd /tmp/s49q; OUT=/tmp/g49/scale25_s5000; mkdir -p $OUT
cp params.yaml $OUT/params.orig.yaml
trap "cp $OUT/params.orig.yaml /tmp/s49q/params.yaml" EXIT
sed -i 's/encoder: pretrained, steps: 2500, smooth_weight: 0.0, init_artifact: artifacts\/models\/base_scratch.pt/encoder: pretrained, steps: 5000, smooth_weight: 0.0, init_artifact: artifacts\/models\/base_scratch.pt/' params.yaml
diff $OUT/params.orig.yaml params.yaml > $OUT/params.diff
"$HERE"/phase2.sh /tmp/s49q $OUT
