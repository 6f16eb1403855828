"""How deep the demonstrations enter each target box: at (and within 1 s of) the sample where it is reached, the
smallest distance to a face of the box (m), intermediate targets and the last one apart. Run in a worktree."""

from pathlib import Path

import numpy as np
import pandas as pd

from lvla.scenes.tables import read_scenes

scenes = read_scenes(Path("artifacts/scenes/envs.parquet"), Path("artifacts/scenes/tasks.parquet"))
rows = []
for r in pd.read_parquet("artifacts/crate/trajectories.parquet").itertuples():
    task, warehouse = scenes.task(r.env_id, r.task_id), scenes.warehouses[r.env_id]
    p = np.stack(r.position)
    for k, (target_id, t) in enumerate(zip(task.target_ids, r.target_times, strict=True)):
        lo, hi = np.asarray(warehouse.targets[target_id].lo), np.asarray(warehouse.targets[target_id].hi)
        i = min(int(round(t * 10)), len(p) - 1)
        near = p[max(0, i - 10) : i + 11]
        rows.append(
            {
                "last": k == len(task.target_ids) - 1,
                "depth_at": float(np.minimum(p[i] - lo, hi - p[i]).min()),
                "depth_max": float(np.minimum(near - lo, hi - near).min(axis=1).max()),
            }
        )
print(pd.DataFrame(rows).groupby("last")[["depth_at", "depth_max"]].describe().round(3).T)
