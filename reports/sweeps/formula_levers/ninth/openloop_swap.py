"""python openloop_swap.py CKPT...: on 480 D⁺ samples (all τ), flow loss with own φ vs another sample's φ (same noise, time),
and |Δ chunk| at k=39 from swapping φ vs redrawing the noise. Reads /tmp/s47/artifacts."""
import sys
from pathlib import Path
import numpy as np, torch
from lvla.models.checkpoint import load_policy
from lvla.models.processor import Processor
from lvla.train.data import read_demonstrations, read_d_plus
from lvla.train.objectives import _batch
A = Path(sys.argv.pop(1)) if sys.argv[1].endswith("artifacts") else Path("/tmp/s47/artifacts")
torch.set_num_threads(2)
demos = read_demonstrations(A/"crate/trajectories.parquet", A/"scenes/envs.parquet", A/"scenes/tasks.parquet",
                            A/"formulas/bank.parquet", A/"render", 32, 40, 301)
samples = read_d_plus(A/"curate/demos.parquet", demos)
rng = np.random.default_rng(0)
pick = samples[rng.choice(len(samples), 480, replace=False)]
perm = rng.permutation(len(pick))
for ck in sys.argv[1:]:
    policy, norm, _ = load_policy(ck, "x")
    policy.eval()
    proc = Processor(policy.cfg, norm)
    g = torch.Generator().manual_seed(1)
    own_l, swp_l, dsw, dno = [], [], [], []
    for i in range(0, len(pick), 48):
        rows = pick[i:i+48]; other = pick[perm[i:i+48]]
        traj, steps = rows[:, 0], rows[:, 1]
        fo = [demos.formulas[int(f)] for f in rows[:, 2]]; fs = [demos.formulas[int(f)] for f in other[:, 2]]
        bo = _batch(proc, demos, traj, steps, fo, torch.device("cpu"))
        bs = _batch(proc, demos, traj, steps, fs, torch.device("cpu"))
        noise = torch.randn(bo["actions"].shape, generator=g); t = torch.rand(len(rows), generator=g)
        with torch.no_grad():
            lo, _ = policy(bo, "none", noise, t); ls, _ = policy(bs, "none", noise, t)
            n1 = torch.randn(bo["actions"].shape, generator=g) * 0.5; n2 = torch.randn(bo["actions"].shape, generator=g) * 0.5
            a = policy.sample_actions(bo, n1); b = policy.sample_actions(bs, n1); c = policy.sample_actions(bo, n2)
        own_l.append(lo.numpy()); swp_l.append(ls.numpy())
        std = torch.tensor(norm.action_std, dtype=torch.float32)
        dsw.append(((a - b) * std).norm(dim=-1)[:, 39].numpy()); dno.append(((a - c) * std).norm(dim=-1)[:, 39].numpy())
    o, s = np.concatenate(own_l), np.concatenate(swp_l)
    d = s - o
    print(f"{ck}: loss own {o.mean():.4f} swapped {s.mean():.4f} diff {d.mean():+.4f} ± {1.96*d.std()/np.sqrt(len(d)):.4f} | "
          f"|Δ chunk k39| swap φ {np.concatenate(dsw).mean():.3f} m, redraw noise {np.concatenate(dno).mean():.3f} m")
