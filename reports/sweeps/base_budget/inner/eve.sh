#!/bin/bash
# usage: eve.sh CKPT OUTDIR "PY_EDIT" : eval on seen96 in /tmp/s49e with params edited (p = params.yaml text)
set -eo pipefail
cd /tmp/s49e; git checkout -q params.yaml
python3 -c "p=open('params.yaml').read(); q=p; $3; assert p!=q, 'edit changed nothing'; open('params.yaml','w').write(p)"
mkdir -p $2; git diff params.yaml > $2/params.diff
WORK=/tmp/s49e /tmp/g49/ev.sh $1 $2
git checkout -q params.yaml
