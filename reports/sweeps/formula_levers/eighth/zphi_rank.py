"""Effective rank of Z_φ = E_STL(φ) over the training bank: how many directions the policy can read φ along.

python reports/sweeps/formula_levers/eighth/zphi_rank.py  (repo root, after `dvc repro pretrain_encoder`)
The participation ratio (Σλ)² / Σλ² of the embedding's covariance spectrum, and the variance share of its top
directions, for the pre-trained encoder and a randomly initialised one (seeded).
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
cfg = EncoderConfig.from_params(params.encoder.architecture, len(signals))


def embed(encoder):
    encoder.eval()
    with torch.no_grad():
        return torch.cat([encoder.encode(list(bank["text"][i : i + 256]), signals) for i in range(0, len(bank), 256)]).numpy()


torch.manual_seed(0)
for name, encoder in (("pre-trained", load_encoder("artifacts/models/stl_encoder.pt", cfg)), ("random", STLEncoder(cfg))):
    z = embed(encoder)
    lam = np.linalg.svd(z - z.mean(axis=0), compute_uv=False) ** 2
    shares = [round(float(lam[:k].sum() / lam.sum()), 3) for k in (1, 2, 3, 8)]
    print(f"{name} E_STL over {len(bank)} training formulas ({z.shape[1]}-d): participation ratio "
          f"{lam.sum() ** 2 / (lam ** 2).sum():.2f}; variance in the top 1 / 2 / 3 / 8 directions {shares}; "
          f"mean ‖e‖ {np.linalg.norm(z, axis=1).mean():.3f}, ‖ē‖ {np.linalg.norm(z.mean(axis=0)):.3f}")
