#!/bin/bash
# the tenth sitting's screen tables from /tmp/g44 (the sixth sitting's msum.py / lsum.py), into summaries/
set -e
source /tmp/screens/env.sh; export PYTHONPATH=/tmp/s48/src
S=$(dirname "$0")/summaries; B=/tmp/screens/base_seen_rollouts.parquet
python /tmp/g44/msum.py m48_tgt_mon m48_tgt_mon_lz > $S/stl_sft_targeted_monitor_table.md
python /tmp/g44/msum.py m48_tany m48_tany_lz m48_tany_s2000 m48_tany_mon_dw20 m48_tany_mon_lz_dw20 > $S/stl_sft_targeted_any_table.md
python /tmp/g44/lsum.py m48_tgt_mon_strong05 m48_tgt_mon $B > $S/logic_targeted_monitor_table.md
python /tmp/g44/lsum.py m48_tany_logic05 m48_tany $B > $S/logic_targeted_any_table.md
python /tmp/g44/lsum.py m48_tany_strong05 m48_tany $B >> $S/logic_targeted_any_table.md
