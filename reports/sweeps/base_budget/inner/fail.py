"""Where failed rollouts miss: the first target never entered, how far outside its box the flight came (L-inf
excess, m), on which axis, and the box's shape. Run in a worktree: python fail.py ROLLOUTS [ENTRIES]."""

import sys
from pathlib import Path

import numpy as np
import pandas as pd

from lvla.evaluate.entries import read_entries
from lvla.evaluate.metrics import visit_steps
from lvla.scenes.tables import read_scenes

rollouts = pd.read_parquet(sys.argv[1])
entries = Path(sys.argv[2] if len(sys.argv) > 2 else "big/seen96.parquet")
scenes = read_scenes(Path("artifacts/scenes/envs.parquet"), Path("artifacts/scenes/tasks.parquet"))
per_env = read_entries(entries, scenes, Path("artifacts/formulas/bank.parquet"))
by_id = {e.entry_id: (env, e) for env, es in per_env.items() for e in es}
rows, shapes = [], []
for r in rollouts.itertuples():
    env, e = by_id[r.entry_id]
    shapes += [tuple(np.round((b[1] - b[0]) / 2, 2)) for b in e.targets]
    p = np.stack(r.trajectory)
    visits = visit_steps(p, e.targets)
    if len(visits) == len(e.targets):
        continue
    k = len(visits)
    box, start = e.targets[k], visits[-1] + 1 if visits else 0
    outside = np.maximum(box[0] - p[start:], 0) + np.maximum(p[start:] - box[1], 0)
    j = int(outside.max(axis=1).argmin())
    rows.append(
        {
            "entry": r.entry_id,
            "env": env,
            "k": k,
            "n": len(e.targets),
            "miss": float(outside[j].max()),
            "axis": int(outside[j].argmax()),
            "step": start + j,
            "half": tuple(np.round((box[1] - box[0]) / 2, 2)),
        }
    )
d = pd.DataFrame(rows)
d["last"] = d.k == d.n - 1
print(f"failed {len(d)} of {len(rollouts)}")
print("missed target index:", d.k.value_counts().sort_index().to_dict(), " of n targets:", d.n.value_counts().to_dict())
print("closest miss (m) quantiles:", d.miss.quantile([0.1, 0.25, 0.5, 0.75, 0.9]).round(3).to_dict())
print("share with miss < 0.1 / 0.2 / 0.5 m:", [round(float((d.miss < t).mean()), 3) for t in (0.1, 0.2, 0.5)])
print("axis of the closest miss (x, y, z):", d.axis.value_counts().sort_index().to_dict())
print("step of closest approach quantiles:", d.step.quantile([0.1, 0.5, 0.9]).to_dict())
print("missed the last target:", int(d["last"].sum()), "an intermediate one:", int((~d["last"]).sum()))
print(d.groupby(["half", "last"]).miss.agg(["size", "median"]).round(3))
print("target visits asked for, by box half-widths:", pd.Series(shapes).value_counts().to_dict())
