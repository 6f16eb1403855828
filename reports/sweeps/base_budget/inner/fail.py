"""Where failed rollouts miss: first missed target index, and how far outside its box (L-inf excess, m)."""
import sys
from pathlib import Path
import numpy as np, pandas as pd
from lvla.scenes.tables import read_scenes
from lvla.evaluate.entries import read_entries
from lvla.evaluate.metrics import visit_steps

roll = pd.read_parquet(sys.argv[1])
ents = Path(sys.argv[2] if len(sys.argv) > 2 else "/tmp/s49/big/seen96.parquet")
scenes = read_scenes(Path("artifacts/scenes/envs.parquet"), Path("artifacts/scenes/tasks.parquet"))
per_env = read_entries(ents, scenes, Path("artifacts/formulas/bank.parquet"))
E = {e.entry_id: (env, e) for env, es in per_env.items() for e in es}
rows = []
for r in roll.itertuples():
    env, e = E[r.entry_id]
    p = np.stack(r.trajectory)
    v = visit_steps(p, e.targets)
    if len(v) == len(e.targets):
        continue
    k = len(v); box = e.targets[k]; start = v[-1] + 1 if v else 0
    q = p[start:]
    out = np.maximum(box[0] - q, 0) + np.maximum(q - box[1], 0)
    linf = out.max(axis=1)
    j = int(linf.argmin())
    rows.append(dict(entry=r.entry_id, env=env, task=e.task_id, k=k, n=len(e.targets), miss=float(linf[j]),
                     ax=int(out[j].argmax()), step=start + j, coll=r.collision, final_d=float(linf[-1])))
d = pd.DataFrame(rows)
print(f"failed {len(d)} of {len(roll)}")
print("missed target index:", d.k.value_counts().sort_index().to_dict(), " of n targets:", d.n.value_counts().to_dict())
print("closest miss (m) quantiles:", d.miss.quantile([.1, .25, .5, .75, .9]).round(3).to_dict())
print("share with miss < 0.1 / 0.2 / 0.5 m:", [(d.miss < t).mean().round(3) for t in (0.1, 0.2, 0.5)])
print("axis of the closest miss (x,y,z):", d.ax.value_counts().sort_index().to_dict())
print("step of closest approach quantiles:", d.step.quantile([.1, .5, .9]).to_dict())
print(d.groupby("env").miss.agg(["size", "median"]).round(3).T)
d["last"] = d.k == d.n - 1
print("missed the last target:", d["last"].sum(), "an intermediate one:", (~d["last"]).sum())
print(d.groupby("last").miss.median().round(3).to_dict())
half = []
for r in d.itertuples():
    env, e = E[r.entry]
    b = e.targets[r.k]; half.append(tuple(np.round((b[1] - b[0]) / 2, 2)))
d["half"] = half
print(d.groupby(["half", "last"]).miss.agg(["size", "median"]).round(3))
tot = []
for r in roll.itertuples():
    env, e = E[r.entry_id]
    for b in e.targets: tot.append(tuple(np.round((b[1] - b[0]) / 2, 2)))
print(pd.Series(tot).value_counts())
