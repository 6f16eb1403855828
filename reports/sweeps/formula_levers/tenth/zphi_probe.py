"""What of φ's syntax can be read linearly from E_STL(φ)? (issue 32, tenth sitting)

python zphi_probe.py [ENCODER.pt ...]   (from a worktree root with artifacts/; default: the run's
artifacts/models/stl_encoder.pt)
Over the 3,480 training formulas, ridge / logistic probes (5-fold CV) from the 64-d embedding to: the template
(structure), the signal, direction and threshold of the first predicate, and the first temporal bound. A random
encoder (seeded) and the formula's own syntax features (one-hot template + the parsed numbers) are the references.
"""

import re
import sys

import numpy as np
import pandas as pd
import torch
from sklearn.linear_model import LogisticRegression, RidgeCV
from sklearn.model_selection import KFold, cross_val_score
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler

from lvla import config
from lvla.models.encoder_checkpoint import load_encoder
from lvla.models.stl_encoder import EncoderConfig, STLEncoder

params = config.load("params.yaml")
signals = list(params.stl.signals)
bank = pd.read_parquet("artifacts/formulas/bank.parquet")
bank = bank[bank["split"] == "train"].reset_index(drop=True)
cfg = EncoderConfig.from_params(params.encoder.architecture, len(signals))
PRED = re.compile(r"\(([xyz]) ([<>]=) (-?[\d.]+)\)")
BOUND = re.compile(r"\[(\d+):(\d+)\]")
first = [PRED.search(t).groups() for t in bank["text"]]
targets = {
    "template (classes)": ("cls", bank["template"].to_numpy()),
    "1st predicate signal": ("cls", np.array([f[0] for f in first])),
    "1st predicate direction": ("cls", np.array([f[1] for f in first])),
    "1st predicate threshold": ("reg", np.array([float(f[2]) for f in first])),
    "1st window start": ("reg", np.array([float(BOUND.search(t).group(1)) for t in bank["text"]])),
    "horizon": ("reg", bank["horizon"].to_numpy(dtype=float)),
}


def embed(encoder):
    encoder.eval()
    with torch.no_grad():
        return torch.cat(
            [encoder.encode(list(bank["text"][i : i + 256]), signals) for i in range(0, len(bank), 256)]
        ).numpy()


def score(x, kind, y):
    if kind == "cls":
        model = make_pipeline(StandardScaler(), LogisticRegression(max_iter=2000))
        return cross_val_score(model, x, y, cv=KFold(5, shuffle=True, random_state=0), scoring="accuracy").mean()
    model = make_pipeline(StandardScaler(), RidgeCV(alphas=np.logspace(-3, 3, 13)))
    return cross_val_score(model, x, y, cv=KFold(5, shuffle=True, random_state=0), scoring="r2").mean()


torch.manual_seed(0)
encoders = [(p, load_encoder(p, cfg)) for p in (sys.argv[1:] or ["artifacts/models/stl_encoder.pt"])]
encoders.append(("random encoder", STLEncoder(cfg)))
rows = {name: embed(e) for name, e in encoders}
for name, z in rows.items():
    print(name, " | ".join(f"{t}: {score(z, k, y):.3f}" for t, (k, y) in targets.items()))
majority = {
    t: (pd.Series(y).value_counts(normalize=True).iloc[0] if k == "cls" else 0.0) for t, (k, y) in targets.items()
}
print("chance (majority class / R² 0)", " | ".join(f"{t}: {v:.3f}" for t, v in majority.items()))
