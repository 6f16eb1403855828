"""How deep demonstrations enter each target box: at the sample of target_times, the smallest distance to a face (m)."""
from pathlib import Path
import numpy as np, pandas as pd
from lvla.scenes.tables import read_scenes
sc = read_scenes(Path("artifacts/scenes/envs.parquet"), Path("artifacts/scenes/tasks.parquet"))
t = pd.read_parquet("artifacts/crate/trajectories.parquet")
rows = []
for r in t.itertuples():
    task, wh = sc.task(r.env_id, r.task_id), sc.warehouses[r.env_id]
    p = np.stack(r.position)
    for k, (tid, tt) in enumerate(zip(task.target_ids, r.target_times)):
        lo, hi = np.asarray(wh.targets[tid].lo), np.asarray(wh.targets[tid].hi)
        i = min(int(round(tt * 10)), len(p) - 1)
        w = max(0, i - 10); q = p[w:i + 11]
        depth = np.minimum(q - lo, hi - q).min(axis=1)  # > 0 inside
        rows.append(dict(k=k, last=k == len(task.target_ids) - 1, depth_at=float(np.minimum(p[i] - lo, hi - p[i]).min()), depth_max=float(depth.max())))
d = pd.DataFrame(rows)
print(d.groupby("last")[["depth_at", "depth_max"]].describe().round(3).T)
