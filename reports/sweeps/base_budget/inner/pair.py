import sys, numpy as np, pandas as pd
a = pd.read_parquet(sys.argv[1] + "/rollouts.parquet"); b = pd.read_parquet(sys.argv[2] + "/rollouts.parquet")
k = ["entry_id", "start"]; m = a[k + ["nl_task", "collision"]].merge(b[k + ["nl_task", "collision"]], on=k, suffixes=("_a", "_b"))
d = m.nl_task_b.astype(int) - m.nl_task_a.astype(int)
rng = np.random.default_rng(0); bs = [d.values[rng.integers(0, len(d), len(d))].mean() for _ in range(2000)]
print(f"{sys.argv[2]} - {sys.argv[1]}: NL {100*d.mean():+.1f} [{100*np.percentile(bs,2.5):+.1f},{100*np.percentile(bs,97.5):+.1f}]  b only {(d>0).sum()} a only {(d<0).sum()}  n {len(d)}")
