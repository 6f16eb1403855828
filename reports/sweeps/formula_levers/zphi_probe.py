"""Linear probe of sign ρ(s, φ) from Z_φ = E_STL(φ): does the embedding carry what the policy must read?

python reports/sweeps/formula_levers/zphi_probe.py  (repo root, after `dvc repro pretrain_encoder`)
Per demonstration s, a ridge map Z_φ -> sign ρ(s, φ) fitted on 80 % of the training formulas (one seeded split,
the same for every s), scored on the other 20 %; beside it the per-s majority sign (the baseline a probe must
beat) and the same probe on a randomly initialised encoder (what the architecture alone carries).
"""
import numpy as np
import pandas as pd
import torch

from lvla import config
from lvla.models.encoder_checkpoint import load_encoder
from lvla.models.stl_encoder import EncoderConfig, STLEncoder

params = config.load("params.yaml")
signals = list(params.stl.signals)
bank = pd.read_parquet("artifacts/formulas/bank.parquet")
bank = bank[bank["split"] == "train"].reset_index(drop=True)
rho = pd.read_parquet("artifacts/monitor/robustness.parquet")
rho = rho[rho["formula_id"].isin(bank["formula_id"])]
Y = np.sign(rho.pivot(index="formula_id", columns="traj_id", values="rho").loc[bank["formula_id"]].to_numpy())
Y[Y == 0] = 1  # ρ = 0 counts as satisfied (the paper's convention)
rng = np.random.default_rng(0)
test = rng.random(len(bank)) < 0.2


def embed(encoder):
    encoder.eval()
    with torch.no_grad():
        return torch.cat([encoder.encode(list(bank["text"][i : i + 256]), signals) for i in range(0, len(bank), 256)]).numpy()


def probe(Z, lam=1.0):
    Z = np.hstack([Z, np.ones((len(Z), 1))])
    A, B = Z[~test], Y[~test]
    W = np.linalg.solve(A.T @ A + lam * np.eye(A.shape[1]), A.T @ B)
    return float((np.sign(Z[test] @ W) == Y[test]).mean())


majority = np.where(Y[~test].mean(axis=0) >= 0, 1, -1)
print(f"{len(bank)} training formulas ({test.sum()} held out), {Y.shape[1]} demonstrations; satisfied {100 * (Y > 0).mean():.1f} %")
print(f"per-demonstration majority sign: {100 * (Y[test] == majority).mean():.1f} %")
cfg = EncoderConfig.from_params(params.encoder.architecture, len(signals))
print(f"probe on the pre-trained E_STL: {100 * probe(embed(load_encoder('artifacts/models/stl_encoder.pt', cfg))):.1f} %")
torch.manual_seed(0)
print(f"probe on a random E_STL: {100 * probe(embed(STLEncoder(cfg))):.1f} %")
