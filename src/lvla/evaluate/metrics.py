"""Per-rollout outcomes and per-split summaries with bootstrap confidence intervals.

* STL satisfied: ρ^φ(s) >= 0 (the paper's convention: zero robustness counts as satisfaction).
* NL task success: the rollout visits every target region of the task in the prescribed order,
  a visit being a sample inside the target box after the previous target's visit.
* collision: any contact of the drone with the floor, a wall or an obstacle.
* safe (the paper's safety table leaves it uncaptioned; our definition): the rollout completes
  the NL task without any collision.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from lvla.seeds import derive_seed

RATES = ("stl_sat", "nl_task", "collision", "safe")


def visit_steps(positions: np.ndarray, targets: np.ndarray) -> list[int]:
    """The sample at which positions (T, 3) enter each target (k, 2, 3), each after the previous visit; stops at
    the first target never entered."""
    out, start = [], 0
    for box in targets:
        inside = np.flatnonzero(((positions[start:] >= box[0]) & (positions[start:] <= box[1])).all(axis=1))
        if not len(inside):
            break
        out.append(start + int(inside[0]))
        start = out[-1] + 1
    return out


def ordered_visits(positions: np.ndarray, targets: np.ndarray) -> bool:
    """Whether positions (T, 3) enter targets (k, 2, 3) one after another, in order (NL task success)."""
    return len(visit_steps(positions, targets)) == len(targets)


def bootstrap_ci(values: Sequence[float], seed: int, resamples: int, level: float) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean."""
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        return float("nan"), float("nan")
    rng = np.random.default_rng(seed)
    means = values[rng.integers(0, len(values), size=(resamples, len(values)))].mean(axis=1)
    tail = (1 - level) / 2 * 100
    return float(np.percentile(means, tail)), float(np.percentile(means, 100 - tail))


def summary_seed(seed: int) -> int:
    """The bootstrap seed of every method's summary: one per global seed, so methods share their resamples."""
    return derive_seed(seed, "eval", "bootstrap") % 2**32


def summarize(rollouts: pd.DataFrame, seed: int, resamples: int, level: float) -> dict[str, dict]:
    """Per split: rates in percent with bootstrap CIs at ``level``, ρ mean ± std and ρ_min, and the count."""
    out = {}
    for split, rows in rollouts.groupby("split", sort=True):
        entry = {
            "rollouts": int(len(rows)),
            "rho_mean": float(rows.rho.mean()),
            "rho_std": float(rows.rho.std(ddof=0)),
            "rho_min": float(rows.rho.min()),
        }
        for i, rate in enumerate(RATES):
            values = rows[rate].astype(float).to_numpy()
            lo, hi = bootstrap_ci(values, seed + i, resamples, level)
            entry[rate] = 100 * float(values.mean())
            entry[f"{rate}_ci"] = [100 * lo, 100 * hi]
        out[str(split)] = entry
    return out


def mcnemar_exact(a: np.ndarray, b: np.ndarray) -> dict:
    """The exact two-sided McNemar test of paired outcomes ``a``, ``b`` (bool, same rollouts).

    Only the discordant pairs count: n_a = #(a, not b), n_b = #(b, not a); under H0 (same rate) each discordant
    pair is a fair coin, so p = min(1, 2·P(X ≤ min(n_a, n_b))) with X ~ Binomial(n_a + n_b, ½).
    """
    a, b = np.asarray(a, dtype=bool), np.asarray(b, dtype=bool)
    only_a, only_b = int((a & ~b).sum()), int((~a & b).sum())
    n = only_a + only_b
    tail = sum(math.comb(n, i) for i in range(min(only_a, only_b) + 1)) / 2**n
    return {"a_only": only_a, "b_only": only_b, "mcnemar_p": min(1.0, 2 * tail)}


def paired_difference(a: pd.DataFrame, b: pd.DataFrame, seed: int, column: str, resamples: int, level: float) -> dict:
    """Mean of a − b over the same (entry, initial state) rollouts, in points, with a bootstrap CI and the exact
    McNemar test of the boolean ``column``."""
    keys = ["entry_id", "start"]
    joined = a[[*keys, column]].merge(b[[*keys, column]], on=keys, suffixes=("_a", "_b"))
    diff = joined[f"{column}_a"].astype(float) - joined[f"{column}_b"].astype(float)
    lo, hi = bootstrap_ci(diff.to_numpy(), seed, resamples, level)
    test = mcnemar_exact(joined[f"{column}_a"].to_numpy(), joined[f"{column}_b"].to_numpy())
    return {"difference": 100 * float(diff.mean()), "ci": [100 * lo, 100 * hi], "pairs": int(len(diff))} | test


def conditioning(own: pd.DataFrame, swapped: pd.DataFrame, seed: int, resamples: int, level: float) -> dict:
    """Per split: STL Sat (%) with each entry's own formula and with a swapped one (lvla.evaluate.counterfactual),
    both scored on the entry's own formula, and the paired gap own − swapped (points, bootstrap CI, McNemar)."""
    out = {}
    for split, rows in own.groupby("split", sort=True):
        other = swapped[swapped.split == split]
        values = other.stl_sat.astype(float).to_numpy()
        lo, hi = bootstrap_ci(values, seed, resamples, level)
        out[str(split)] = {
            "stl_sat": 100 * float(rows.stl_sat.mean()),
            "swapped_stl_sat": 100 * float(values.mean()),
            "swapped_stl_sat_ci": [100 * lo, 100 * hi],
            "gap": paired_difference(rows, other, seed, "stl_sat", resamples, level),
        }
    return out
