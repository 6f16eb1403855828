"""The report README's note on which Seen entries chose the swept settings."""

from __future__ import annotations

from lvla.report.readme import _selection_note
from lvla.report.summary import FRESH

WITH_FRESH = {"a_vs_b": {"all": {}, "seen": {}, FRESH: {}}}
WITHOUT_FRESH = {"a_vs_b": {"all": {}, "seen": {}}}


def test_no_entry_chose_says_so_whatever_the_comparisons_hold():
    for paired in (WITHOUT_FRESH, WITH_FRESH):
        note = _selection_note(0, paired)
        assert "No Seen entry of this run is marked" in note and "first" not in note


def test_chosen_entries_are_counted_and_the_fresh_comparison_named():
    note = _selection_note(12, WITH_FRESH)
    assert "first 12 entries" in note and "after them alone" in note


def test_a_split_with_nothing_after_the_chosen_entries_says_no_comparison_is_free():
    note = _selection_note(12, WITHOUT_FRESH)
    assert "no entries after them" in note and "after them alone" not in note
