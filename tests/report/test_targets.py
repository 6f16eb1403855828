"""The targets table: each bar checked per split on hand-set numbers, and a missing comparison never 'met'."""

from __future__ import annotations

import pandas as pd

from lvla.report.conditioning import COLUMNS
from lvla.report.tables import MAIN_METHODS, SPLIT_NAMES, SPLITS, method_name
from lvla.report.targets import target_rules, targets_markdown


def _metrics() -> dict:
    rates = {m: {"stl_sat": 40.0, "nl_task": 80.0, "collision": 2.0} for m in MAIN_METHODS}
    out = {m: {s: dict(r) for s in SPLITS} for m, r in rates.items()}
    out["base"]["seen"] |= {"nl_task": 86.0, "collision": 1.0}  # meets both base bars on Seen only
    out["logic_vla"]["seen"] |= {"stl_sat": 70.0, "nl_task": 83.0, "collision": 4.0}  # 86 − 3, 1 + 3: both kept
    out["logic_vla"]["unseen_parameter"] |= {"stl_sat": 55.0, "nl_task": 76.9}  # 80 − 3 = 77: lost by 0.1
    out["smooth_2x"]["unseen_structure"]["stl_sat"] = 60.0  # beats Logic-VLA (40) there
    return out


def _paired() -> dict:
    return {
        "logic_vla_vs_stl_sft": {
            "seen": {"difference": 12.0, "ci": [4.0, 20.0]},  # ≥ 10, above 0, half-width 8
            "unseen_parameter": {"difference": 11.0, "ci": [-1.0, 23.0]},  # straddles 0
            "unseen_structure": {"difference": 2.0, "ci": [-3.0, 7.0]},
        }
    }


def _conditioning() -> pd.DataFrame:
    index = pd.MultiIndex.from_tuples([(SPLIT_NAMES[s], method_name("logic_vla")) for s in SPLITS])
    rows = [[70, 55, 15.0, 5.0, 25.0, 0.01], [55, 50, 10.0, -1.0, 21.0, 0.2], [40, 40, 0.0, -3.0, 3.0, 1.0]]
    return pd.DataFrame(rows, index, list(COLUMNS))


def _met() -> dict[str, list]:
    return {name: [rule(s).met for s in SPLITS] for name, rule in target_rules(_metrics(), _paired(), _conditioning())}


def test_each_bar_on_hand_set_numbers():
    met = _met()
    assert met["base NL task ≥ 85 %"] == [True, False, False]
    assert met["base collisions ≤ 10 %"] == [True, True, True]
    assert met["Logic-VLA − STL-SFT STL Sat ≥ +10, interval above 0"] == [True, False, False]
    assert met["Logic-VLA the highest STL Sat of the five (Unseen splits)"] == [None, True, False]
    assert met["Logic-VLA NL task ≥ base − 3"] == [True, False, True]
    assert met["Logic-VLA collisions ≤ base + 3"] == [True, True, True]
    assert met["Logic-VLA conditioning gap ≥ +10, interval above 0"] == [True, False, False]
    assert met["paired half-width of Logic-VLA − STL-SFT ≤ 8"] == [True, False, True]  # 8.0 / 12.0 / 5.0


def test_a_comparison_the_run_did_not_make_is_not_computed_not_met():
    rules = dict(target_rules(_metrics(), _paired(), _conditioning()))
    check = rules["Logic-VLA − base STL Sat ≥ +20"]("seen")
    assert check.met is None and "add [logic_vla, base] to report.comparisons" in check.shown


def test_the_markdown_counts_only_decided_checks():
    text = targets_markdown(_metrics(), _paired(), _conditioning())
    assert "| base NL task ≥ 85 % | met (86.0) | **missed** (80.0) | **missed** (80.0) |" in text
    assert "met (83.0; base 86.0)" in text
    # 9 targets × 3 splits = 27, less the 3 uncomputed (no base comparison) and Seen's "highest" (not a target)
    assert text.rstrip().endswith("14 of 23 checks met.")
