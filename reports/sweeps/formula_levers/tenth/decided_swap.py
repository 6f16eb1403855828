"""Open loop on the φ-decided D⁺ samples (tenth sitting): does the trained policy fit them by φ?

DECIDED_WEIGHT=2 FAMILY_CRATE=… PYTHONPATH=<tree>/src python decided_swap.py CKPT…   (from the screen worktree)
On 480 seeded φ-decided samples (decided_site.py's definition), the flow loss with the own φ against with another
φ-decided sample's φ (same noise and flow time), as ninth/openloop_swap.py does on all of D⁺.
"""

import sys
from pathlib import Path

import numpy as np
import torch
from sitecustomize import _decided, _original
from synth_phi import run_demonstrations

from lvla.models.checkpoint import load_policy
from lvla.models.processor import Processor
from lvla.train.objectives import _batch

torch.set_num_threads(2)
a = Path("artifacts")
demos = run_demonstrations(a)
samples = _original(a / "curate/demos.parquet", demos)
decided = samples[_decided(samples)]
rng = np.random.default_rng(0)
pick = decided[rng.choice(len(decided), 480, replace=False)]
other = pick[rng.permutation(len(pick))]
for ck in sys.argv[1:]:
    policy, norm, _ = load_policy(ck, "x")
    policy.eval()
    proc = Processor(policy.cfg, norm)
    g = torch.Generator().manual_seed(1)
    own, swapped = [], []
    for i in range(0, len(pick), 48):
        rows, oth = pick[i : i + 48], other[i : i + 48]
        fo = [demos.formulas[int(f)] for f in rows[:, 2]]
        fs = [demos.formulas[int(f)] for f in oth[:, 2]]
        bo = _batch(proc, demos, rows[:, 0], rows[:, 1], fo, torch.device("cpu"))
        bs = _batch(proc, demos, rows[:, 0], rows[:, 1], fs, torch.device("cpu"))
        noise = torch.randn(bo["actions"].shape, generator=g)
        t = torch.rand(len(rows), generator=g)
        with torch.no_grad():
            own.append(policy(bo, "none", noise, t)[0].numpy())
            swapped.append(policy(bs, "none", noise, t)[0].numpy())
    o, s = np.concatenate(own), np.concatenate(swapped)
    d = s - o
    print(
        f"{ck}: φ-decided samples, flow loss own φ {o.mean():.4f}, another's {s.mean():.4f}, "
        f"difference {d.mean():+.4f} ± {1.96 * d.std() / np.sqrt(len(d)):.4f}"
    )
