"""Per comparable group: how much of the spread of its D⁺ chunks φ explains at τ = 0, how far the φ-conditional
means lie apart (m, at the chunk's last action), and how many rollout pairs have formulas pointing both ways.
Run from the project root after `dvc pull` or `dvc repro curate`: python reports/sweeps/formula_levers/phi_gap.py"""
import pandas as pd, numpy as np, itertools, sys
cur = sys.argv[1] if len(sys.argv) > 1 else 'artifacts/curate'
t = pd.read_parquet('artifacts/crate/trajectories.parquet').set_index('traj_id')
d = pd.read_parquet(f'{cur}/demos.parquet')
r = pd.read_parquet('artifacts/monitor/robustness.parquet')
K = 40
def chunk(tid, s=0):
    p = np.stack(t.loc[tid, 'position']); idx = np.minimum(np.arange(s + 1, s + 1 + K), len(p) - 1)
    return (p[idx] - p[min(s, len(p)-1)]).ravel()
tot_w, tot_b, n_rev, n_pairs_ab, groups_rev = 0, 0, 0, 0, 0
exp = []
for gid, rows in d.groupby('group_id'):
    members = sorted(rows.traj_id.unique())
    C = {m: chunk(m) for m in members}
    X = np.stack([C[m] for m in rows.traj_id]); mu = X.mean(0)
    total = ((X - mu) ** 2).sum()
    within = sum(((np.stack([C[m] for m in fr.traj_id]) - np.stack([C[m] for m in fr.traj_id]).mean(0)) ** 2).sum() for _, fr in rows.groupby('formula_id'))
    if total > 0: exp.append(1 - within / total)
    tot_w += within; tot_b += total
    sat = {f: set(fr.traj_id) for f, fr in rows.groupby('formula_id')}
    # reversed: A,B and φ,ψ in the group's kept formulas, A in sat φ not ψ, B in sat ψ not φ
    rev = 0
    for a, b in itertools.combinations(members, 2):
        fa = [f for f in sat if a in sat[f] and b not in sat[f]]; fb = [f for f in sat if b in sat[f] and a not in sat[f]]
        n_pairs_ab += 1
        if fa and fb: rev += 1
    n_rev += rev; groups_rev += rev > 0
print(f'groups {d.group_id.nunique()}, D+ rows {len(d)}; members in D+ per group: median {d.groupby("group_id").traj_id.nunique().median()}')
print(f'share of the τ=0 chunk spread (over D+ rows of a group) that φ explains: pooled {1 - tot_w / tot_b:.3f}, median per group {np.median(exp):.3f}')
print(f'rollout pairs of a group with a φ only A satisfies and a ψ only B satisfies: {n_rev}/{n_pairs_ab}; groups with any: {groups_rev}')
# magnitude at the chunk's last action and at later decision steps
for s in (0, 20, 40):
    dist_phi, dist_all = [], []
    for gid, rows in d.groupby('group_id'):
        C = {m: chunk(m, s).reshape(K, 3)[-1] for m in rows.traj_id.unique()}
        X = np.stack([C[m] for m in rows.traj_id]); mu = X.mean(0)
        dist_all.append(np.linalg.norm(X - mu, axis=1).mean())
        dist_phi.append(np.mean([np.linalg.norm(np.stack([C[m] for m in fr.traj_id]).mean(0) - mu) for _, fr in rows.groupby('formula_id')]))
    print(f'step {s}: last action of the chunk: mean |rollout - group mean| {np.mean(dist_all):.3f} m, mean |φ-mean - group mean| {np.mean(dist_phi):.3f} m')
