"""Could the monitor features explain D⁺'s chunk labels beyond the state? MLP regression, trajectories held out.
Inputs: (a) state features (x y z sinψ cosψ v t); (b) + monitor features of the sample's own φ; (c) + another sample's φ."""
from pathlib import Path
import numpy as np, torch
from lvla.models.processor import state_features
from lvla.stl.online import monitor_batch
from lvla.stl.parser import parse
from lvla.train.data import read_demonstrations, read_d_plus
import sys
A = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/s47/artifacts")
torch.set_num_threads(1)
demos = read_demonstrations(A/"crate/trajectories.parquet", A/"scenes/envs.parquet", A/"scenes/tasks.parquet",
                            A/"formulas/bank.parquet", A/"render", 32, 40, 301)
S = read_d_plus(A/"curate/demos.parquet", demos)
rng = np.random.default_rng(0)
S = S[rng.choice(len(S), min(len(S), 12000), replace=False)]
traj, steps, fids = S[:, 0], S[:, 1], S[:, 2]
_, _, states = demos.observations(traj, steps)
X0 = state_features(states, steps, True)
Y = np.stack([demos.chunk_at(int(t), int(s)) - demos.position_at(int(t), int(s)) for t, s in zip(traj, steps)]).reshape(len(S), -1)
trees = {}
def tr(f):
    if f not in trees: trees[f] = parse(demos.formulas[int(f)], ("x", "y", "z"))
    return trees[f]
hist = [demos.histories([t], [s], st[None])[0] for t, s, st in zip(traj, steps, states)]
def mon(fs):
    m, mask = monitor_batch([tr(f) for f in fs], hist, ("x", "y", "z"))
    return m.reshape(len(fs), -1)
Mown = mon(fids); Mshuf = mon(fids[rng.permutation(len(fids))])
ids = np.unique(traj); held = set(rng.choice(ids, len(ids) // 5, replace=False).tolist())
te = np.array([t in held for t in traj]); trn = ~te
def fit(X):
    X = (X - X[trn].mean(0)) / (X[trn].std(0) + 1e-6); Yn = (Y - Y[trn].mean(0)) / (Y[trn].std(0) + 1e-6)
    X, Yn = torch.tensor(X, dtype=torch.float32), torch.tensor(Yn, dtype=torch.float32)
    torch.manual_seed(0)
    net = torch.nn.Sequential(torch.nn.Linear(X.shape[1], 256), torch.nn.SiLU(), torch.nn.Linear(256, 256), torch.nn.SiLU(), torch.nn.Linear(256, Y.shape[1]))
    opt = torch.optim.Adam(net.parameters(), 1e-3)
    itr = np.where(trn)[0]
    for ep in range(3000):
        b = torch.tensor(rng.choice(itr, 256))
        loss = (net(X[b]) - Yn[b]).pow(2).mean(); opt.zero_grad(); loss.backward(); opt.step()
    with torch.no_grad():
        e = (net(X[te]) - Yn[te]).pow(2).mean().item()
    return 1 - e  # R² (per-dim standardized)
print(A, "samples", len(S), "held-out R² of chunk offsets:")
print(" state only        ", round(fit(X0), 4))
print(" state + monitor φ ", round(fit(np.concatenate([X0, Mown], 1)), 4))
print(" state + shuffled φ", round(fit(np.concatenate([X0, Mshuf], 1)), 4))
