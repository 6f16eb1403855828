"""NL task of screen B minus screen A on the same (entry, start) rollouts, with a paired bootstrap interval."""

import sys

import numpy as np
import pandas as pd

a, b = (pd.read_parquet(d + "/rollouts.parquet") for d in sys.argv[1:3])
keys = ["entry_id", "start"]
m = a[[*keys, "nl_task"]].merge(b[[*keys, "nl_task"]], on=keys, suffixes=("_a", "_b"))
d = (m.nl_task_b.astype(int) - m.nl_task_a.astype(int)).to_numpy()
rng = np.random.default_rng(0)
means = d[rng.integers(0, len(d), size=(2000, len(d)))].mean(axis=1)
lo, hi = np.percentile(means, [2.5, 97.5]) * 100
print(
    f"{sys.argv[2]} - {sys.argv[1]}: NL {100 * d.mean():+.1f} [{lo:+.1f},{hi:+.1f}]  "
    f"b only {(d > 0).sum()} a only {(d < 0).sum()}  n {len(d)}"
)
