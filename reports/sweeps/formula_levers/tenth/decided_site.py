"""sitecustomize for one screen (tenth sitting): the φ-decided D⁺ samples of the targeted branches drawn
DECIDED_WEIGHT times as often, on the monitor-token tree (the eighth patch's `decided_weight`, which that tree
lacks, emulated). Copied as `src/sitecustomize.py` into the screen worktree; active only with DECIDED_WEIGHT set.

A sample (traj i, step τ, φ) is at a shared observation when a trajectory j of its family (the same CRATE draw:
its parent and branches) flew the same samples up to step s_ij ≥ τ and parts within the chunk (τ + K > s_ij); it
is φ-decided when no such j is labelled in D⁺ with φ. Families and branch steps come from the branch-column crate
table (FAMILY_CRATE)."""

import os

if os.environ.get("DECIDED_WEIGHT"):
    import numpy as np
    import pandas as pd

    from lvla.train import data as _data

    _original = _data.read_d_plus
    _K, _RATE = 40, 10

    def _decided(samples: np.ndarray) -> np.ndarray:
        cols = ["traj_id", "env_id", "task_id", "route", "timing", "draw", "branch", "branch_time"]
        t = pd.read_parquet(os.environ["FAMILY_CRATE"], columns=cols)
        t["family"] = t.groupby(["env_id", "task_id", "route", "timing", "draw"]).ngroup()
        t["split"] = np.where(t.branch > 0, np.round(t.branch_time * _RATE).astype(int), 10**6)
        family, split = dict(zip(t.traj_id, t.family, strict=True)), dict(zip(t.traj_id, t.split, strict=True))
        members = t.groupby("family").traj_id.apply(list).to_dict()
        labelled = {(int(a), int(f)) for a, _, f in samples[:, :3]}
        out = np.zeros(len(samples), dtype=bool)
        for n, (i, tau, f) in enumerate(samples[:, :3]):
            shared = [j for j in members[family[int(i)]] if j != i and tau <= min(split[int(i)], split[j]) < tau + _K]
            out[n] = bool(shared) and all((j, int(f)) not in labelled for j in shared)
        return out

    def read_d_plus(*args, **kwargs):
        samples = _original(*args, **kwargs)
        mask = _decided(samples)
        w = int(os.environ["DECIDED_WEIGHT"])
        print(f"decided_site: {mask.mean():.3f} of {len(samples)} D⁺ samples φ-decided, drawn {w} ×", flush=True)
        return np.concatenate([samples, np.tile(samples[mask], (w - 1, 1))])

    _data.read_d_plus = read_d_plus
