"""The supervision built from the retained formula-groups: D⁺, P and the encoder's S_pre.

* D⁺: every clearly satisfying rollout of a retained (C, φ), with the action-window starts W_i =
  {0, w, 2w, ...} below its length (w = ``window_stride``, a multiple of the render stride so every
  window start has rendered observations). A chunk reaching past the end is completed by holding
  the final rest state, as the monitor's episodes are. Ours: ``window_horizon`` keeps only the starts
  at steps <= it, where a group's rollouts still start alike and φ, not the flight so far, says which
  of them to follow (issue 32: mid-flight, the context already decides the chunk).
* P: the pairs admitted by G, with the shared task and environment.
* S_pre ⊆ D × Φ: (trajectory, formula) pairs drawn uniformly from the training split, half with
  ρ >= 0 and half with ρ < 0 (balanced, so sign accuracy is not won by predicting the majority),
  a ``validation_fraction`` of them held out, plus a balanced set on Unseen Parameter formulas on
  which the encoder is evaluated but never trained.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from lvla.seeds import row_keys, row_uniforms


def demos(
    labelled: pd.DataFrame,
    combos: pd.DataFrame,
    lengths: pd.Series,
    window_stride: int,
    window_horizon: int | None = None,
) -> pd.DataFrame:
    """D⁺ rows (traj_id, formula_id, group_id, window_starts); ``lengths``: samples per traj_id; window
    starts at steps <= ``window_horizon`` only, when it is given."""
    keys = ["group_id", "formula_id"]
    rows = labelled[labelled["satisfied"]].merge(combos[keys], on=keys)
    rows = rows.sort_values(["group_id", "formula_id", "traj_id"]).reset_index(drop=True)
    ends = [
        int(lengths[t]) if window_horizon is None else min(int(lengths[t]), window_horizon + 1) for t in rows["traj_id"]
    ]
    starts = [np.arange(0, end, window_stride, dtype=np.int32) for end in ends]
    return rows[["traj_id", "formula_id", "group_id"]].assign(window_starts=starts)


def balanced_sample(pool: pd.DataFrame, total: int, seed: int, stage: str) -> pd.DataFrame:
    """Up to ``total`` rows, half with ρ >= 0 and half with ρ < 0 (fewer when a side runs out), sorted.

    Each side keeps its rows with the smallest per-(trajectory, formula) seeded keys, so one row more or
    less in the pool changes at most one pick.
    """
    keyed = pool.assign(_key=row_keys(seed, stage, pool["traj_id"].to_numpy(), pool["formula_id"].to_numpy()))
    positive, negative = keyed[keyed["rho"] >= 0], keyed[keyed["rho"] < 0]
    half = min(total // 2, len(positive), len(negative))
    picks = [side.nsmallest(half, "_key") for side in (positive, negative)]
    return pd.concat(picks).drop(columns="_key").sort_values(["traj_id", "formula_id"]).reset_index(drop=True)


def pretrain_pairs(
    robustness: pd.DataFrame,
    train_ids: np.ndarray,
    unseen_parameter_ids: np.ndarray,
    pairs: int,
    validation_fraction: float,
    unseen_pairs: int,
    seed: int,
) -> pd.DataFrame:
    """S_pre: (traj_id, formula_id, rho, part) with part in train | validation | unseen_parameter."""
    train = balanced_sample(robustness[robustness["formula_id"].isin(train_ids)], pairs, seed, "curate/pre")
    coin = row_uniforms(seed, "curate/pre/validation", train["traj_id"].to_numpy(), train["formula_id"].to_numpy())
    held = coin < validation_fraction
    train = train.assign(part=np.where(held, "validation", "train"))
    unseen_pool = robustness[robustness["formula_id"].isin(unseen_parameter_ids)]
    unseen = balanced_sample(unseen_pool, unseen_pairs, seed, "curate/pre/unseen").assign(part="unseen_parameter")
    return pd.concat([train, unseen]).reset_index(drop=True)[["traj_id", "formula_id", "rho", "part"]]
