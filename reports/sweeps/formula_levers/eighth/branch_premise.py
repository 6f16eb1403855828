"""How often does a training formula separate a branch from its parent (clearly sat vs clearly viol)?"""
import numpy as np, pandas as pd, pyarrow.parquet as pq
t = pq.read_table("artifacts/crate/trajectories.parquet", columns=["traj_id","env_id","task_id","route","timing","draw","branch","branch_time","n_samples"]).to_pandas()
rob = pq.read_table("artifacts/monitor/robustness.parquet").to_pandas()
bank = pq.read_table("artifacts/formulas/bank.parquet").to_pandas()
train = bank.loc[bank.split=="train","formula_id"].to_numpy()
rob = rob[rob.formula_id.isin(train)]
R = rob.pivot(index="traj_id", columns="formula_id", values="rho")
eps = 0.05
S = np.where(R.values >= eps, 1, np.where(R.values <= -eps, -1, 0))
idx = {tid: i for i, tid in enumerate(R.index)}
key = ["env_id","task_id","route","timing","draw"]
parents = t[t.branch == 0].set_index(key)["traj_id"]
br = t[t.branch > 0]
sep, same_grp = [], []
for _, row in br.iterrows():
    p = parents.loc[tuple(row[key])]
    a, b = S[idx[p]], S[idx[row.traj_id]]
    sep.append(((a * b) == -1).mean())
print(f"branches {len(br)}: mean share of training formulas separating branch from parent {np.mean(sep):.3f}, median {np.median(sep):.3f}")
# baseline: two different CRATE draws of the same task (parents)
rng = np.random.default_rng(0); base = []
par = t[t.branch == 0]
for (e, k), g in par.groupby(["env_id","task_id"]):
    ids = g.traj_id.to_numpy()
    for _ in range(20):
        i, j = rng.choice(ids, 2, replace=False)
        base.append(((S[idx[i]] * S[idx[j]]) == -1).mean())
print(f"two draws of one task: mean share separating {np.mean(base):.3f}")
print("branch time quantiles", np.quantile(br.branch_time, [0, .25, .5, .75, 1]))
