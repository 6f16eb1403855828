"""Comparable rollout groups C_k and the candidate group-formula combinations Q_0 = C × Φ.

Neighbourhood rule: the start region S of every warehouse is cut into a grid of ``start_cells``
cells (per axis); rollouts of the same (environment, NL task) whose initial state s_0 falls in the
same cell form one group. S is small (0.4 x 0.4 x 0.2 m by default), so a cell is a local
neighbourhood of the initial-state distribution, and every group shares task and environment.
Groups smaller than ``min_group_size`` cannot contrast anything and are dropped.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd


def start_cells(starts: np.ndarray, region_lo: np.ndarray, region_hi: np.ndarray, cells: Sequence[int]) -> np.ndarray:
    """Flat cell index of each start (N, 3) in its own start region ((N, 3) corners), row-major over axes."""
    cells = np.asarray(cells)
    frac = (starts - region_lo) / np.maximum(region_hi - region_lo, 1e-12)
    index = np.clip(np.floor(frac * cells).astype(int), 0, cells - 1)
    return np.ravel_multi_index(index.T, cells)


def rollout_groups(rollouts: pd.DataFrame, cells: Sequence[int], min_size: int) -> pd.DataFrame:
    """Assign ``group_id`` to rollouts (columns traj_id, env_id, task_id, cell); small groups get none.

    Returns the rollouts that belong to a group, with ``group_id`` numbered in (env, task, cell) order.
    """
    size = rollouts.groupby(["env_id", "task_id", "cell"])["traj_id"].transform("size")
    kept = rollouts[size >= min_size].sort_values(["env_id", "task_id", "cell", "traj_id"]).copy()
    kept["group_id"] = kept.groupby(["env_id", "task_id", "cell"], sort=True).ngroup().astype(np.int32)
    return kept.reset_index(drop=True)


def candidates(robustness: pd.DataFrame, groups: pd.DataFrame, formula_ids: np.ndarray) -> pd.DataFrame:
    """Q_0: every (grouped rollout, formula) with its ρ, for the given (training) formulas."""
    picked = robustness[robustness["formula_id"].isin(formula_ids)]
    return picked.merge(groups[["traj_id", "group_id"]], on="traj_id", how="inner")
