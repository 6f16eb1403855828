"""Why the NL task fails: per screen, of the 72 Seen rollouts, how many targets each reached in order, and collisions.
usage: python failures.py NAME[:method]... (base = the base's Seen rollouts)"""
import sys
from pathlib import Path
import numpy as np, pandas as pd
from lvla.evaluate.entries import read_entries
from lvla.evaluate.metrics import visit_steps
from lvla.scenes.tables import read_scenes

S = Path("/tmp/screens"); A = Path("/tmp/screen/artifacts")
scenes = read_scenes(A / "scenes/envs.parquet", A / "scenes/tasks.parquet")
entries = {e.entry_id: e for es in read_entries(S / "seen_entries.parquet", scenes, A / "formulas/bank.parquet").values() for e in es}
for arg in sys.argv[1:]:
    name, _, m = arg.partition(":")
    path = S / "base_seen_rollouts.parquet" if name == "base" else S / name / f"rollouts_{m or 'stl_sft'}.parquet"
    r = pd.read_parquet(path)
    reached, total, last = [], [], []
    for row in r.itertuples():
        e = entries[row.entry_id]
        traj = np.stack(row.trajectory) if row.trajectory.dtype == object else np.asarray(row.trajectory)
        v = visit_steps(traj[:, :3], e.targets)
        reached.append(len(v)); total.append(len(e.targets)); last.append(v[-1] if v else -1)
    reached, total = np.array(reached), np.array(total)
    fail = reached < total
    print(f"{arg}: NL {100 * (~fail).mean():.1f}% | failed {fail.sum()}: reached 0/{(fail & (reached == 0)).sum()}, "
          f"short by 1: {(fail & (reached == total - 1)).sum()}, other: {(fail & (reached > 0) & (reached < total - 1)).sum()}; "
          f"failed with collision {(fail & r.collision.values).sum()}; targets per task {np.bincount(total).tolist()}; "
          f"mean last visit step (successes) {np.mean([l for l, f in zip(last, fail) if not f]):.0f}")
    zero = np.flatnonzero(reached == 0)
    disp = []
    for k in zero:
        row = r.iloc[k]
        traj = np.stack(row.trajectory) if row.trajectory.dtype == object else np.asarray(row.trajectory)
        disp.append(np.linalg.norm(traj[:, :3] - traj[0, :3], axis=1).max())
    print("   reached none: entries", sorted(set(r.entry_id.values[zero].tolist())), "max displacement m", np.round(disp, 1).tolist())
    envs = pd.read_parquet(S / "seen_entries.parquet").set_index("entry_id").env_id
    wrong = 0
    for k in zero:
        row = r.iloc[k]
        traj = np.stack(row.trajectory) if row.trajectory.dtype == object else np.asarray(row.trajectory)
        w = scenes.warehouses[int(envs[row.entry_id])]
        entered = [i for i, t in enumerate(w.targets) if i > 0 and ((traj[:, :3] >= t.lo) & (traj[:, :3] <= t.hi)).all(axis=1).any()]
        wrong += bool(entered)
    print(f"   reached none but entered another target of the warehouse: {wrong} of {len(zero)}")
