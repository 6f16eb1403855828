#!/bin/bash
set -x
while pgrep -f "chain1.sh" > /dev/null; do sleep 20; done
C=/tmp/g49/p2s5000/base.pt
/tmp/g49/eve.sh $C /tmp/g49/p2s5000/noise025 "p=p.replace('noise_scale: 0.5 ','noise_scale: 0.25',1)"
/tmp/g49/eve.sh $C /tmp/g49/p2s5000/steps10 "p=p.replace('inference_steps: 5 ','inference_steps: 10',1)"
/tmp/g49/eve.sh $C /tmp/g49/p2s5000/noise075 "p=p.replace('noise_scale: 0.5 ','noise_scale: 0.75',1)"
