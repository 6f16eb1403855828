"""python branch_separation.py DATA... : how far a branch flies from its parent 1-4 s after the branch point
(median and q90 over all branches), for each DATA folder holding crate/trajectories.parquet (the branch patch's)."""
import sys

import numpy as np

from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA, trajectories_from_table

for root in sys.argv[1:]:
    trajectories = trajectories_from_table(read_table(f"{root}/crate/trajectories.parquet", TRAJECTORIES_SCHEMA, "crate"))
    parents = {(t.env_id, t.task_id, t.route, t.timing, t.draw): t for t in trajectories if t.branch == 0}
    gaps = {h: [] for h in (10, 20, 30, 40)}
    for t in trajectories:
        if t.branch == 0:
            continue
        p, k = parents[(t.env_id, t.task_id, t.route, t.timing, t.draw)], int(round(t.branch_time * 10))
        for h in gaps:
            a, b = t.position[min(k + h, len(t.position) - 1)], p.position[min(k + h, len(p.position) - 1)]
            gaps[h].append(np.linalg.norm(a - b))
    print(root, {f"{h // 10} s": (round(float(np.median(v)), 3), round(float(np.quantile(v, 0.9)), 3)) for h, v in gaps.items()})
