"""Can this STL-SFT recipe learn φ at all, where φ alone decides part of the label? (issue 32, tenth sitting)

python synth_phi.py train KIND OUT [pipeline/train.py args...]   # STL-SFT on D⁺ with a synthetic φ-decided shift
python synth_phi.py probe KIND CKPT...                          # how much of that shift the policy reproduces

Every D⁺ label chunk a_k gets a_k + c · A · (k+1)/K · x̂ (A = 0.5 m, a ramp along x): c = ±1 is decided by the
formula alone, so the same observation carries two labels under two classes of φ and nothing but φ tells them apart.
KIND picks c(φ):
  pc1     sign of E_STL(φ)'s projection on the bank's first principal direction (about its median): linear in what
          the encoder hands over, so only the policy's pathway W_p → prefix → expert is tested;
  hash    a random ±1 per formula (seeded): the encoder must also separate formulas it was not trained to separate;
  clock   pc1 × (+1 before step 150, −1 after): φ's effect depends on the context (here the clock), as a real
          formula's does (the eighth sitting's "cancels over contexts" reading);
  dir     the direction of φ's first predicate (+1 for ≥, −1 for ≤): a property of the formula's meaning, which
          E_STL's embedding gives linearly for 76 % of the formulas (`zphi_probe.py`) and the monitor tokens exactly;
  pc1_sNN pc1 on the trajectories of a fixed NN % subset only (a hash of traj_id), the rest labelled as flown: as in
          D⁺, φ matters only in some contexts, which the policy must tell from the observation (the probe then
          reads those trajectories' samples only).
Run from a worktree whose artifacts/ is the run's (it reads params.yaml and artifacts/ in the cwd; for
`policy.spec_monitor`, the ninth sitting's monitor.patch tree).
The probe flies nothing: on 480 seeded D⁺ samples it draws the chunk with the own φ and with a φ of the other class
(same noise, scale 0.5) and prints the mean of c·(Δx at k = 39) / 2A, the share of the synthetic shift reproduced
(1: all of it, 0: φ ignored), and the flow loss on the synthetic labels with the own and the other class's φ.
"""

import re
import runpy
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import torch

from lvla import config
from lvla.models.encoder_checkpoint import load_encoder
from lvla.models.stl_encoder import EncoderConfig
from lvla.train import objectives

A_METRES, K, CLOCK_SPLIT = 0.5, 40, 150


def classes(kind: str) -> dict[str, int]:
    """c(φ) ∈ {−1, +1} for every bank formula text."""
    params = config.load("params.yaml")
    signals = list(params.stl.signals)
    texts = list(pd.read_parquet("artifacts/formulas/bank.parquet")["text"])
    if kind == "dir":
        return {t: 1 if re.search(r"[<>]=", t).group(0) == ">=" else -1 for t in texts}
    if kind == "hash":
        signs = np.random.default_rng(7).choice([-1, 1], len(texts))
        return dict(zip(texts, signs.tolist(), strict=True))
    cfg = EncoderConfig.from_params(params.encoder.architecture, len(signals))
    enc = load_encoder("artifacts/models/stl_encoder.pt", cfg).eval()
    with torch.no_grad():
        z = torch.cat([enc.encode(texts[i : i + 256], signals) for i in range(0, len(texts), 256)]).numpy()
    u = np.linalg.svd(z - z.mean(0), full_matrices=False)[2][0]
    proj = (z - z.mean(0)) @ u
    return dict(zip(texts, np.where(proj > np.median(proj), 1, -1).tolist(), strict=True))


def in_subset(kind: str, traj) -> np.ndarray:
    """(B,) whether each trajectory's labels carry the shift (every one unless KIND is pc1_sNN)."""
    share = int(kind.split("_s")[1]) if "_s" in kind else 100
    return (np.asarray(traj, dtype=np.int64) * 2654435761 % 2**32) % 100 < share


def shift(kind: str, c: dict[str, int], formulas, steps, traj) -> np.ndarray:
    """(B, K, 3) metres added to each label chunk."""
    sign = np.array([c[f] for f in formulas], dtype=np.float64) * in_subset(kind, traj)
    if kind == "clock":
        sign = sign * np.where(np.asarray(steps) < CLOCK_SPLIT, 1.0, -1.0)
    ramp = A_METRES * np.arange(1, K + 1) / K
    out = np.zeros((len(sign), K, 3))
    out[:, :, 0] = sign[:, None] * ramp[None, :]
    return out


def patch(kind: str, c: dict[str, int]) -> None:
    """Every batch built by `lvla.train.objectives` from here on carries the synthetic labels."""
    original = objectives._batch

    def synthetic(processor, demos, traj, steps, formulas, device, *args, **kwargs):
        batch = original(processor, demos, traj, steps, formulas, device, *args, **kwargs)
        if formulas is not None:
            std = torch.as_tensor(processor.normalizer.action_std, dtype=torch.float32)
            extra = torch.as_tensor(shift(kind, c, formulas, steps, traj), dtype=torch.float32) / std
            batch["actions"] = batch["actions"] + extra.to(batch["actions"].device)
        return batch

    objectives._batch = synthetic


def run_demonstrations(a: Path):
    """The run's demonstrations (its render resolution, chunk and episode length), as the train stage reads them."""
    from lvla.train.data import read_demonstrations

    return read_demonstrations(
        a / "crate/trajectories.parquet",
        a / "scenes/envs.parquet",
        a / "scenes/tasks.parquet",
        a / "formulas/bank.parquet",
        a / "render",
        32,
        K,
        301,
    )


def train(kind: str, argv: list[str]) -> None:
    patch(kind, classes(kind))
    sys.path.insert(0, "pipeline")
    sys.argv = ["pipeline/train.py", *argv]
    runpy.run_path("pipeline/train.py", run_name="__main__")


def probe(kind: str, checkpoints: list[str]) -> None:
    from lvla.models.checkpoint import load_policy
    from lvla.models.processor import Processor
    from lvla.train.data import read_d_plus

    torch.set_num_threads(2)
    c = classes(kind)
    a = Path("artifacts")
    demos = run_demonstrations(a)
    samples = read_d_plus(a / "curate/demos.parquet", demos)
    rng = np.random.default_rng(0)
    samples = samples[in_subset(kind, samples[:, 0])]
    pick = samples[rng.choice(len(samples), 480, replace=False)]
    by_class = {s: [f for f, t in demos.formulas.items() if c[t] == s] for s in (-1, 1)}
    patch(kind, c)
    for ck in checkpoints:
        policy, norm, _ = load_policy(ck, "x")
        policy.eval()
        proc = Processor(policy.cfg, norm)
        g = torch.Generator().manual_seed(1)
        share, own_l, oth_l = [], [], []
        std = torch.tensor(norm.action_std, dtype=torch.float32)
        for i in range(0, len(pick), 48):
            rows = pick[i : i + 48]
            traj, steps = rows[:, 0], rows[:, 1]
            fo = [demos.formulas[int(f)] for f in rows[:, 2]]
            fx = [demos.formulas[int(by_class[-c[f]][rng.integers(len(by_class[-c[f]]))])] for f in fo]
            bo = objectives._batch(proc, demos, traj, steps, fo, torch.device("cpu"))
            bx = objectives._batch(proc, demos, traj, steps, fx, torch.device("cpu"))
            bx_own_labels = dict(bx, actions=bo["actions"])  # the own φ's labels under the other class's φ
            noise = torch.randn(bo["actions"].shape, generator=g)
            t = torch.rand(len(rows), generator=g)
            with torch.no_grad():
                lo, _ = policy(bo, "none", noise, t)
                lx, _ = policy(bx_own_labels, "none", noise, t)
                n1 = torch.randn(bo["actions"].shape, generator=g) * 0.5
                d = (policy.sample_actions(bo, n1) - policy.sample_actions(bx, n1)) * std
            sign = torch.as_tensor(shift(kind, c, fo, steps, traj)[:, -1, 0] / A_METRES, dtype=torch.float32)
            share.append((sign * d[:, -1, 0] / (2 * A_METRES)).numpy())
            own_l.append(lo.numpy())
            oth_l.append(lx.numpy())
        s, lo, lx = np.concatenate(share), np.concatenate(own_l), np.concatenate(oth_l)
        print(
            f"{kind} {ck}: share of the φ-decided shift reproduced {s.mean():+.3f}"
            f" ± {1.96 * s.std() / np.sqrt(len(s)):.3f} "
            f"| flow loss on the synthetic labels: own φ {lo.mean():.4f}, other class's φ {lx.mean():.4f}"
        )


if __name__ == "__main__":
    mode, kind = sys.argv[1], sys.argv[2]
    train(kind, sys.argv[3:]) if mode == "train" else probe(kind, sys.argv[3:])
