"""S_pre's balanced sample: half ρ >= 0, half ρ < 0, chosen by per-row keys."""

from __future__ import annotations

import numpy as np
import pandas as pd

from lvla.curate.datasets import balanced_sample, demos, pretrain_pairs
from lvla.curate.entries import round_robin


def _pool(n: int) -> pd.DataFrame:
    traj = np.arange(n) // 4
    return pd.DataFrame({"traj_id": traj, "formula_id": np.arange(n) % 4, "rho": np.where(np.arange(n) % 3, 0.2, -0.2)})


def test_balanced_and_sorted():
    picked = balanced_sample(_pool(90), 20, seed=0, stage="s")
    assert (picked["rho"] >= 0).sum() == 10 and (picked["rho"] < 0).sum() == 10
    assert picked.equals(picked.sort_values(["traj_id", "formula_id"]).reset_index(drop=True))


def test_one_short_side_limits_both():
    pool = _pool(90)
    few_negative = pool[(pool["rho"] >= 0) | (pool["traj_id"] < 3)]  # traj 0-2 hold 4 of the 30 negatives
    assert len(balanced_sample(few_negative, 40, seed=0, stage="s")) == 2 * (few_negative["rho"] < 0).sum()


def test_one_row_fewer_moves_at_most_one_pick():
    pool = _pool(400)
    before = balanced_sample(pool, 60, seed=1, stage="s")
    pick = before.iloc[5]
    rest = pool[~((pool.traj_id == pick.traj_id) & (pool.formula_id == pick.formula_id))]
    after = balanced_sample(rest, 60, seed=1, stage="s")
    rows = {tuple(r) for r in before[["traj_id", "formula_id"]].to_numpy()}
    rows_after = {tuple(r) for r in after[["traj_id", "formula_id"]].to_numpy()}
    assert len(after) == 60 and len(rows - rows_after) == 1 and len(rows_after - rows) == 1


def test_validation_coin_is_per_row():
    # a row's train/validation part does not depend on which other rows S_pre holds
    pool = _pool(400)
    small = pretrain_pairs(pool, np.arange(4), np.array([], dtype=int), 60, 0.3, 0, seed=2)
    large = pretrain_pairs(pool, np.arange(4), np.array([], dtype=int), 200, 0.3, 0, seed=2)
    both = small.merge(large, on=["traj_id", "formula_id"], suffixes=("_small", "_large"))
    assert len(both) > 20 and (both["part_small"] == both["part_large"]).all()
    assert set(small["part"]) == {"train", "validation"}


def test_round_robin_keeps_other_keys_picks_when_a_candidate_leaves():
    ids = np.arange(60)
    candidates = pd.DataFrame({"env_id": ids % 3, "task_id": ids // 3, "formula_id": ids % 5})
    before = round_robin(candidates, "formula_id", 10, seed=4, stage="e")
    assert (before["formula_id"].value_counts() == 2).all()  # ten picks cycle over the five formulas
    gone = before.iloc[0]
    rest = candidates[(candidates.env_id != gone.env_id) | (candidates.task_id != gone.task_id)]
    after = round_robin(rest, "formula_id", 10, seed=4, stage="e")
    others = before[before.formula_id != gone.formula_id]
    assert len(after) == 10 and len(others.merge(after)) == len(others)


def test_demos_window_starts_by_hand():
    labelled = pd.DataFrame(
        {"group_id": [0, 0, 1], "formula_id": [5, 5, 5], "traj_id": [1, 2, 3], "satisfied": [True, False, True]}
    )
    combos = pd.DataFrame({"group_id": [0, 1], "formula_id": [5, 5]})
    lengths = pd.Series({1: 25, 2: 30, 3: 9})
    full = demos(labelled, combos, lengths, window_stride=10)
    assert full["traj_id"].tolist() == [1, 3]  # only satisfying rollouts are labels
    assert [w.tolist() for w in full["window_starts"]] == [[0, 10, 20], [0]]
    early = demos(labelled, combos, lengths, window_stride=10, window_horizon=10)
    assert [w.tolist() for w in early["window_starts"]] == [[0, 10], [0]]
    assert [w.tolist() for w in demos(labelled, combos, lengths, 10, window_horizon=0)["window_starts"]] == [[0], [0]]
