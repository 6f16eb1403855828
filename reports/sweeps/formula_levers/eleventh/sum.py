"""Per screen dir: NL task, STL Sat, collisions (own φ), the conditioning gap (own − swapped, scored on own φ) and,
with --ref DIR, STL Sat and NL task minus the reference's on the same rollouts; paired bootstrap 95 % intervals."""

import sys
from pathlib import Path

import numpy as np
import pandas as pd

KEYS = ["entry_id", "start"]


def boot(d):
    rng = np.random.default_rng(0)
    m = d[rng.integers(0, len(d), size=(2000, len(d)))].mean(axis=1)
    lo, hi = np.percentile(m, [2.5, 97.5]) * 100
    return f"{100 * d.mean():+5.1f} [{lo:+.1f},{hi:+.1f}]"


def read(d):
    base = d if Path(d).name.startswith("run_") else d + "/eval"
    return pd.read_parquet(base + "/rollouts.parquet"), pd.read_parquet(base + "/swapped.parquet")


args = sys.argv[1:]
ref = None
if "--ref" in args:
    i = args.index("--ref")
    ref = read(args[i + 1])[0]
    args = args[:i] + args[i + 2 :]
for d in args:
    try:
        own, sw = read(d)
    except FileNotFoundError:
        print(d, "-")
        continue
    m = own[[*KEYS, "stl_sat"]].merge(sw[[*KEYS, "stl_sat"]], on=KEYS, suffixes=("", "_sw"))
    gap = boot(m.stl_sat.astype(int).to_numpy() - m.stl_sat_sw.astype(int).to_numpy())
    line = (
        f"{d.split('/')[-1]:28s} NL {100 * own.nl_task.mean():5.1f} Sat {100 * own.stl_sat.mean():5.1f} "
        f"coll {100 * own.collision.mean():4.1f} gap {gap}"
    )
    if ref is not None:
        p = own[[*KEYS, "stl_sat", "nl_task"]].merge(ref[[*KEYS, "stl_sat", "nl_task"]], on=KEYS, suffixes=("", "_r"))
        line += f" | dSat {boot(p.stl_sat.astype(int).to_numpy() - p.stl_sat_r.astype(int).to_numpy())}"
        line += f" dNL {boot(p.nl_task.astype(int).to_numpy() - p.nl_task_r.astype(int).to_numpy())}"
    print(line + f" n {len(own)}")
