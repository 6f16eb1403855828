"""F and G on hand-built groups with hand-computed outcomes."""

from __future__ import annotations

import numpy as np
import pandas as pd

from lvla.curate.groups import rollout_groups, start_cells
from lvla.curate.rules import cap_per_group, informative, label, match_pairs
from tests.defaults import pair_rule, selection_rule

# One group of five rollouts, three formulas. ε⁺ = ε⁻ = 0.1.
#   formula 0: ρ = [0.5, 0.3, -0.4, -0.2, 0.05]  -> C⁺ {0, 1}, C⁻ {2, 3}, traj 4 ambiguous: kept
#   formula 1: ρ = [0.5, 0.6, 0.7, 0.8, -0.3]    -> satisfied fraction 0.8, within [0.1, 0.9]: kept
#   formula 2: ρ = [0.5, 0.6, 0.7, 0.8, 0.9]     -> no violator: dropped
#   formula 3: ρ = [0.05, -0.05, 0.0, 0.2, -0.3] -> ambiguous fraction 0.6 > 0.5: dropped
RHO = {
    0: [0.5, 0.3, -0.4, -0.2, 0.05],
    1: [0.5, 0.6, 0.7, 0.8, -0.3],
    2: [0.5, 0.6, 0.7, 0.8, 0.9],
    3: [0.05, -0.05, 0.0, 0.2, -0.3],
}
STARTS = pd.DataFrame({"traj_id": range(5), "sx": [0.0, 0.1, 0.05, 0.5, 0.0], "sy": 0.0, "sz": 0.0})
RULE = selection_rule(eps_sat=0.1, eps_viol=0.1, sat_fraction=(0.1, 0.9), max_ambiguous_fraction=0.5)


def _labelled():
    rows = [(t, f, r) for f, values in RHO.items() for t, r in enumerate(values)]
    q0 = pd.DataFrame(rows, columns=["traj_id", "formula_id", "rho"]).assign(group_id=0)
    return label(q0, RULE)


def test_selection_rule_f():
    kept = informative(_labelled(), RULE)
    assert kept["formula_id"].tolist() == [0, 1]
    assert kept[["n", "n_satisfying", "n_violating"]].values.tolist() == [[5, 2, 2], [5, 4, 1]]
    strict = informative(_labelled(), selection_rule(eps_sat=0.1, eps_viol=0.1, sat_fraction=(0.1, 0.7)))
    assert strict["formula_id"].tolist() == [0]  # formula 1's 0.8 is now too easy


def test_pair_rule_g_distance_and_cap():
    combos = informative(_labelled(), RULE)
    pairs = match_pairs(_labelled(), combos, STARTS, pair_rule(max_start_distance=0.3, max_pairs_per_positive=1))
    # formula 0: positives 0 (x=0) and 1 (x=0.1), negatives 2 (x=0.05) and 3 (x=0.5, too far from both)
    # formula 1: positives 0..3, negative 4 (x=0): within 0.3 of 0, 1, 2; not of 3 (0.5)
    got = pairs[["formula_id", "pos_traj_id", "neg_traj_id"]].values.tolist()
    assert got == [[0, 0, 2], [0, 1, 2], [1, 0, 4], [1, 1, 4], [1, 2, 4]]
    np.testing.assert_allclose(pairs["start_distance"], [0.05, 0.05, 0.0, 0.1, 0.05])
    wide = match_pairs(_labelled(), combos, STARTS, pair_rule(max_start_distance=1.0, max_pairs_per_positive=2))
    assert wide[wide.formula_id == 0][["pos_traj_id", "neg_traj_id"]].values.tolist() == [
        [0, 2],
        [0, 3],
        [1, 2],
        [1, 3],
    ]


def test_cap_per_group_is_seeded_and_bounded():
    combos = pd.DataFrame({"group_id": [0] * 5 + [1] * 2, "formula_id": [10, 11, 12, 13, 14, 20, 21]})
    a, b = cap_per_group(combos, 3, seed=7), cap_per_group(combos, 3, seed=7)
    assert a.equals(b) and (a.groupby("group_id").size() == [3, 2]).all()
    assert set(a.loc[a.group_id == 0, "formula_id"]) <= {10, 11, 12, 13, 14}
    assert a.loc[a.group_id == 1, "formula_id"].tolist() == [20, 21]  # under the cap: all kept
    picks = {tuple(cap_per_group(combos, 3, seed=s).loc[lambda f: f.group_id == 0, "formula_id"]) for s in range(8)}
    assert len(picks) > 1  # the subset depends on the seed


def test_cap_per_group_moves_one_pick_when_one_formula_leaves():
    # keyed picks: dropping a formula the cap did not keep changes nothing; dropping a kept one swaps in one
    combos = pd.DataFrame({"group_id": 0, "formula_id": range(40)})
    kept = set(cap_per_group(combos, 10, seed=3)["formula_id"])
    unkept = next(f for f in range(40) if f not in kept)
    assert set(cap_per_group(combos[combos.formula_id != unkept], 10, seed=3)["formula_id"]) == kept
    dropped = min(kept)
    after = set(cap_per_group(combos[combos.formula_id != dropped], 10, seed=3)["formula_id"])
    assert len(after) == 10 and len(kept - after) == 1 and len(after - kept) == 1


def test_groups_by_start_cell():
    lo, hi = np.zeros((4, 3)), np.full((4, 3), 1.0)
    starts = np.array([[0.1, 0.1, 0.5], [0.2, 0.3, 0.5], [0.9, 0.1, 0.5], [0.6, 0.7, 0.5]])
    assert start_cells(starts, lo, hi, (2, 2, 1)).tolist() == [0, 0, 2, 3]
    rollouts = pd.DataFrame({"traj_id": range(4), "env_id": 0, "task_id": 0, "cell": [0, 0, 2, 3]})
    grouped = rollout_groups(rollouts, (2, 2, 1), min_size=2)
    assert grouped["traj_id"].tolist() == [0, 1] and grouped["group_id"].tolist() == [0, 0]
