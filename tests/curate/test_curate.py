"""The whole curate step on the real pipeline's tiny data: leaks, pairing invariants, determinism, errors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from lvla.crate.generate import instance_for
from lvla.crate.plan import plan_instance
from lvla.curate.construct import CurateError, curate
from lvla.curate.entries import EntryCounts
from lvla.monitor.check import robustness_matrix
from lvla.monitor.episodes import episode_signals
from lvla.scenes.tasks import make_tasks
from lvla.scenes.warehouse import generate_warehouse
from lvla.stl.bank import BankConfig, BankCounts, build_bank
from lvla.stl.templates import SamplerRanges
from tests.crate.instances import SMALL
from tests.defaults import curate_config, pair_rule, scene_config

SPEC = curate_config(pretrain_pairs=200, unseen_parameter_pairs=40, entries=EntryCounts(2, 2, 2, 3, 0.95))


@pytest.fixture(scope="module")
def data():
    warehouses = [generate_warehouse(e, scene_config(), np.random.default_rng(e)) for e in range(2)]
    trajectories = []
    for w in warehouses:
        for task in make_tasks(w, np.random.default_rng(10 + w.env_id)):
            trajectories += plan_instance(instance_for(w, task), replace(SMALL, max_trajectories=8), seed=3)[0]
    rollouts = pd.DataFrame(
        {
            "traj_id": range(len(trajectories)),
            "env_id": [t.env_id for t in trajectories],
            "task_id": [t.task_id for t in trajectories],
            "n_samples": [len(t.position) for t in trajectories],
        }
    )
    first = np.stack([t.position[0] for t in trajectories])
    rollouts = rollouts.assign(sx=first[:, 0], sy=first[:, 1], sz=first[:, 2])
    ranges = SamplerRanges(("x", "y", "z"), {"x": (0.5, 9.5), "y": (0.5, 7.5), "z": (0.2, 3.0)}, 150, 5, 2)
    bank = build_bank(BankConfig(BankCounts(4, 2, 6), 3, ranges, 50), seed=0)
    rho = robustness_matrix(episode_signals([t.position for t in trajectories], 301), bank.text.tolist(), "xyz")
    robustness = pd.DataFrame(
        {
            "traj_id": np.repeat(rollouts.traj_id, len(bank)),
            "formula_id": np.tile(bank.formula_id, len(rollouts)),
            "rho": rho.ravel(),
        }
    )
    regions = {w.env_id: w.start_box for w in warehouses}
    return rollouts, regions, robustness, bank


def test_no_held_out_structure_leaks_and_pairs_are_matched(data):
    rollouts, regions, robustness, bank = data
    out = curate(rollouts, regions, robustness, bank, SPEC, seed=1)
    split = bank.set_index("formula_id")["split"]
    for frame in (out.groups, out.demos, out.pairs):
        assert (split[frame["formula_id"]] == "train").all()
    assert set(split[out.pretrain.loc[out.pretrain.part != "unseen_parameter", "formula_id"]]) == {"train"}
    assert set(split[out.pretrain.loc[out.pretrain.part == "unseen_parameter", "formula_id"]]) == {"unseen_parameter"}
    where = rollouts.set_index("traj_id")
    for side in ("pos_traj_id", "neg_traj_id"):
        assert (where.loc[out.pairs[side], "env_id"].to_numpy() == out.pairs["env_id"]).all()
        assert (where.loc[out.pairs[side], "task_id"].to_numpy() == out.pairs["task_id"]).all()
    rho = robustness.set_index(["traj_id", "formula_id"])["rho"]
    assert (rho.loc[list(zip(out.pairs.pos_traj_id, out.pairs.formula_id, strict=True))].to_numpy() >= 0.05).all()
    assert (rho.loc[list(zip(out.pairs.neg_traj_id, out.pairs.formula_id, strict=True))].to_numpy() <= -0.05).all()
    assert (out.groups["n_pairs"] >= 1).all()  # every retained combination contributes preference pairs
    assert out.stats["ours"]["preference_pairs"] == len(out.pairs)


def test_entries_are_feasible_and_split_correctly(data):
    rollouts, regions, robustness, bank = data
    out = curate(rollouts, regions, robustness, bank, SPEC, seed=1)
    entries = out.entries.merge(bank[["formula_id", "split", "text"]], on="formula_id", suffixes=("", "_bank"))
    assert (entries["split"].map({"seen": "train"}).fillna(entries["split"]) == entries["split_bank"]).all()
    assert not set(entries.loc[entries.split == "unseen_parameter", "text"]) & set(
        bank.loc[bank.split == "train", "text"]
    )
    joined = robustness.merge(rollouts[["traj_id", "env_id", "task_id"]], on="traj_id")
    for row in entries.itertuples():
        demos = joined[
            (joined.env_id == row.env_id) & (joined.task_id == row.task_id) & (joined.formula_id == row.formula_id)
        ]
        assert (demos.rho >= 0).any()
        lo, hi = regions[row.env_id]
        assert ((row.initial_states >= lo) & (row.initial_states <= hi)).all() and row.initial_states.shape == (3, 3)


def test_deterministic(data):
    a = curate(*data, SPEC, seed=2)
    b = curate(*data, SPEC, seed=2)
    for name in ("groups", "demos", "pairs", "pretrain"):
        pd.testing.assert_frame_equal(getattr(a, name), getattr(b, name))
    assert a.stats == b.stats


def test_rules_that_remove_everything_say_which_param_to_relax(data):
    with pytest.raises(CurateError, match="pair rule G admits no pair; relax curate.max_start_distance"):
        curate(*data, replace(SPEC, pairs=pair_rule(max_start_distance=1e-9)), seed=1)
    with pytest.raises(CurateError, match="no comparable group"):
        curate(*data, replace(SPEC, min_group_size=10_000), seed=1)
    with pytest.raises(CurateError, match="curate.entries.unseen_structure"):
        curate(*data, replace(SPEC, entries=EntryCounts(1, 1, 10_000, 2, 0.95)), seed=1)


def test_raising_a_split_count_appends_entries_and_keeps_the_others(data):
    a = curate(*data, SPEC, seed=1).entries
    b = curate(*data, replace(SPEC, entries=EntryCounts(3, 2, 2, 3, 0.95)), seed=1).entries
    for split in ("seen", "unseen_parameter", "unseen_structure"):
        old, new = (e[e.split == split].reset_index(drop=True) for e in (a, b))
        assert len(new) == len(old) + (split == "seen")
        kept = new.iloc[: len(old)]
        pd.testing.assert_frame_equal(
            kept[["env_id", "task_id", "formula_id", "seed"]], old[["env_id", "task_id", "formula_id", "seed"]]
        )
        for x, y in zip(kept.initial_states, old.initial_states, strict=True):
            np.testing.assert_array_equal(x, y)
