"""`lvla diagnose coverage`: hand-counted φ-contrast, the shared ranking, and agreement with the curate stage."""

from __future__ import annotations

import pandas as pd
import pytest

from lvla.cli import main
from lvla.curate.construct import curate
from lvla.curate.rules import cap_per_group
from lvla.diagnose.coverage import UNCAPPED, admitted, cap_table, coverage, shared_cap
from tests.curate.test_curate import SPEC, data  # noqa: F401 (the module fixture: the tiny pipeline's data)


def _combos(by_group: dict[int, list[int]]) -> pd.DataFrame:
    rows = [(g, f) for g, fs in by_group.items() for f in fs]
    return pd.DataFrame(rows, columns=["group_id", "formula_id"])


def test_coverage_counts_groups_per_formula_by_hand():
    # formula 1 labels groups 0, 1, 2; formulas 2 and 3 one group each
    got = coverage(_combos({0: [1, 2], 1: [1, 3], 2: [1]}), d_plus_rows=7)
    assert got == {
        "combinations": 5,
        "groups": 3,
        "formulas": 3,
        "groups_per_formula_median": 1.0,
        "groups_per_formula_mean": pytest.approx(5 / 3),
        "formulas_in_3_groups": 1,
        "d_plus_rows": 7,
    }


def test_the_shared_ranking_keeps_the_same_formulas_in_every_group():
    combos = _combos({g: list(range(10)) for g in range(4)})
    kept = shared_cap(combos, 2, seed=0)
    per_group = kept.groupby("group_id")["formula_id"].apply(frozenset)
    assert len(per_group) == 4 and per_group.nunique() == 1 and len(per_group.iloc[0]) == 2
    assert cap_per_group(combos, 2, seed=0).groupby("group_id")["formula_id"].apply(frozenset).nunique() > 1


def test_the_current_cap_reproduces_the_curate_stage(data):  # noqa: F811
    rollouts, regions, robustness, bank = data
    out = curate(rollouts, regions, robustness, bank, SPEC, seed=1)
    train_ids = bank.loc[bank["split"] == "train", "formula_id"].to_numpy()
    labelled, paired = admitted(rollouts, regions, robustness, train_ids, SPEC)
    cap = SPEC.selection.max_formulas_per_group
    keys = ["group_id", "formula_id"]
    mine = cap_per_group(paired, cap, seed=1)[keys].sort_values(keys).reset_index(drop=True)
    assert mine.equals(out.groups[keys].sort_values(keys).reset_index(drop=True).astype(mine.dtypes))
    lengths = rollouts.set_index("traj_id")["n_samples"]
    rows = cap_table(labelled, paired, lengths, [cap, UNCAPPED], SPEC.window_stride, seed=1)
    at_cap = next(r for r in rows if r["selection"] == "per_group" and r["cap"] == cap)
    assert at_cap["d_plus_rows"] == len(out.demos) and at_cap["combinations"] == len(out.groups)
    uncapped = next(r for r in rows if r["cap"] == UNCAPPED)
    assert uncapped["combinations"] == len(paired) >= at_cap["combinations"]
    assert [r["selection"] for r in rows] == ["per_group", "per_group", "shared"]  # shared uncapped is the same


@pytest.mark.parametrize("caps", ["", "six", "6,-1"])
def test_bad_caps_get_one_line_and_exit_status_2(caps, capsys):
    assert main(["diagnose", "coverage", "--caps", caps]) == 2
    err = capsys.readouterr().err
    assert "--caps" in err and len(err.strip().splitlines()) == 1
