"""Paired comparisons of the report: per split, and on the Seen entries that chose nothing."""

from __future__ import annotations

import pandas as pd

from lvla.report.summary import FRESH, fresh_seen, paired_comparisons


def _rollouts(split_ids: list[tuple[str, int]], sat: list[bool]) -> pd.DataFrame:
    return pd.DataFrame(
        {"split": [s for s, _ in split_ids], "entry_id": [i for _, i in split_ids], "start": 0, "stl_sat": sat}
    )


# Seen entries 0, 1, 2 (one start each), then one entry of each Unseen split.
IDS = [("seen", 0), ("seen", 1), ("seen", 2), ("unseen_parameter", 3), ("unseen_structure", 4)]
A = _rollouts(IDS, [True, True, False, True, False])
B = _rollouts(IDS, [False, True, True, True, False])


def test_fresh_seen_is_the_seen_entries_after_the_selection():
    assert fresh_seen(A, 1).entry_id.tolist() == [1, 2]
    assert fresh_seen(A, 3).empty


def test_the_comparison_is_also_given_on_the_fresh_seen_entries():
    out = paired_comparisons({"a": A, "b": B}, [("a", "b")], seed=0, resamples=200, level=0.95, selection_entries=1)[
        "a_vs_b"
    ]
    # Seen: a − b = (1, 0, −1) → 0 points; fresh (entries 1, 2): (0, −1) → −50 points, one discordant pair for b.
    assert out["seen"]["difference"] == 0.0 and out["seen"]["pairs"] == 3
    assert out[FRESH]["difference"] == -50.0 and out[FRESH]["pairs"] == 2
    assert (out[FRESH]["a_only"], out[FRESH]["b_only"]) == (0, 1) and out[FRESH]["mcnemar_p"] == 1.0
    assert out["all"]["difference"] == 0.0 and out["all"]["pairs"] == 5


def test_no_fresh_row_when_the_selection_covers_the_split_or_is_zero():
    for n in (0, 3, 10):
        out = paired_comparisons({"a": A, "b": B}, [("a", "b")], 0, 200, 0.95, selection_entries=n)["a_vs_b"]
        assert FRESH not in out and set(out) == {"all", "seen", "unseen_parameter", "unseen_structure"}
