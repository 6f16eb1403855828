"""The conditioning table: own vs swapped STL Sat per (split, method), and its files."""

from __future__ import annotations

import pandas as pd
import pytest

from lvla.report.conditioning import COLUMNS, conditioning_frame, write_conditioning


def _rollouts(sat: list[bool], split: str) -> pd.DataFrame:
    return pd.DataFrame({"entry_id": range(len(sat)), "start": 0, "split": split, "stl_sat": sat})


def test_rows_follow_split_then_method_order_and_hold_the_gap(tmp_path):
    own = {
        "base": pd.concat([_rollouts([True, False], "unseen_parameter"), _rollouts([True, True], "seen")]),
        "logic_vla": pd.concat([_rollouts([True, True], "seen"), _rollouts([True, False], "unseen_parameter")]),
    }
    swapped = {
        "base": own["base"],
        "logic_vla": pd.concat([_rollouts([False, True], "seen"), _rollouts([True, False], "unseen_parameter")]),
    }
    frame = conditioning_frame(own, swapped, seed=0, resamples=200, level=0.95)
    assert list(frame.columns) == list(COLUMNS)
    assert list(frame.index) == [
        ("Seen", "π0.5 (base)"),
        ("Seen", "Logic-VLA"),
        ("Unseen Parameter", "π0.5 (base)"),
        ("Unseen Parameter", "Logic-VLA"),
    ]
    row = frame.loc[("Seen", "Logic-VLA")]
    assert (row["STL Sat, own φ"], row["STL Sat, swapped φ"], row["gap (points)"]) == (100.0, 50.0, 50.0)
    assert row["McNemar p"] == pytest.approx(1.0)  # one discordant pair: 2 · ½, capped at 1
    assert (frame.loc[("Seen", "π0.5 (base)"), "gap (points)"]) == 0.0
    md, csv = write_conditioning(frame, tmp_path)
    assert "Logic-VLA" in md.read_text() and len(pd.read_csv(csv)) == 4
    frame.loc[("Seen", "Logic-VLA"), "McNemar p"] = 0.000123
    md, csv = write_conditioning(frame, tmp_path)
    assert "| 0.000123 |" in md.read_text() and pd.read_csv(csv)["McNemar p"].min() == pytest.approx(0.000123)
