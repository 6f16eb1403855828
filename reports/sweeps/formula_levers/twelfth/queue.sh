#!/bin/bash
# The twelfth sitting's screens, in the order they ran, on the fresh-clone run's checkpoints ($H/artifacts/models).
set -eo pipefail
T="$(cd "$(dirname "$0")" && pwd)"
source $T/env.sh
M=$H/artifacts/models
$T/seen96.sh
for m in base stl_sft logic_vla; do $T/ev.sh $m $M/$m.pt $G/run_$m; done
mkdir -p $G/ckpt
for spec in "ipo 0.5 0" "gauss 1 1" "gauss 1 2" "permute 1 1" "gauss 3 1"; do
  set -- $spec
  name=$1_$2_$3
  python $T/perturb.py $M/stl_sft.pt $M/logic_vla.pt $G/ckpt/$name.pt $1 $2 $3 | tee $G/ckpt/$name.txt
  $T/ev.sh logic_vla $G/ckpt/$name.pt $G/$name/eval
done
