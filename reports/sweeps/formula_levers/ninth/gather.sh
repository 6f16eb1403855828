#!/bin/bash
N=/work/main/reports/sweeps/formula_levers/ninth/summaries
source /tmp/screens/env.sh; export PYTHONPATH=/tmp/s47b/src
for s in m47_def m47_mon m47_mon_lz m47_br_mon m47_br_mon_lz m47_strong m47_mon_strong m47_logic m47_mon_logic; do
  mkdir -p $N/$s
  for d in /tmp/g44/$s/seed*; do k=${d##*seed}
    for f in $d/summary_*.json; do cp $f $N/$s/$(basename $f .json | sed "s/_seed[0-9]//")_seed$k.json; done
    [ -f $d/train.json ] && cp $d/train.json $N/$s/train_seed$k.json
  done
done
cd /tmp/s47b
python /tmp/g44/msum.py m47_def m47_mon > $N/stl_sft_default_table.md
python /tmp/g44/msum.py lora_zero m47_mon_lz > $N/stl_sft_lora_table.md
python /tmp/g44/msum.py br2_split_lz m47_br_mon_lz m47_br_mon > $N/stl_sft_branches_table.md
python /tmp/g44/lsum.py m47_strong m47_def /tmp/screens/base_seen_rollouts.parquet > $N/logic_strong_table.md
python /tmp/g44/lsum.py m47_mon_strong m47_mon /tmp/screens/base_seen_rollouts.parquet > $N/logic_mon_strong_table.md
python /tmp/g44/lsum.py m47_logic m47_def /tmp/screens/base_seen_rollouts.parquet > $N/logic_default_table.md
python /tmp/g44/lsum.py m47_mon_logic m47_mon /tmp/screens/base_seen_rollouts.parquet > $N/logic_mon_default_table.md
