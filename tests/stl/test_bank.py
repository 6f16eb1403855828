"""The formula bank and its splits."""

from __future__ import annotations

import pytest

from lvla.stl.bank import BankConfig, BankCounts, BankError, build_bank
from lvla.stl.parser import parse
from lvla.stl.tables import split_counts, structures_of
from lvla.stl.templates import SamplerRanges

RANGES = SamplerRanges(("x", "y", "z"), {"x": (0.5, 9.5), "y": (0.5, 7.5), "z": (0.2, 3.0)}, 120, 5, 2)


@pytest.fixture(scope="module")
def bank():
    return build_bank(BankConfig(BankCounts(3, 2, 4), 3, RANGES, 50), seed=11)


def test_split_sizes(bank):
    assert split_counts(bank) == {"train": 87 * 3, "unseen_parameter": 87 * 2, "unseen_structure": 3 * 4}
    assert bank.formula_id.tolist() == list(range(len(bank)))


def test_held_out_structures_never_leak(bank):
    held = set(structures_of(bank, "unseen_structure"))
    assert len(held) == 3
    assert held.isdisjoint(structures_of(bank, "train"))
    assert held.isdisjoint(structures_of(bank, "unseen_parameter"))
    assert set(structures_of(bank, "unseen_parameter")) == set(structures_of(bank, "train"))


def test_every_formula_distinct_and_parsable(bank):
    assert bank.text.is_unique
    for text, h in zip(bank.text, bank.horizon, strict=True):
        assert parse(text) is not None and h <= RANGES.max_horizon


def test_deterministic_and_splits_independent(bank):
    again = build_bank(BankConfig(BankCounts(3, 2, 4), 3, RANGES, 50), seed=11)
    assert again.equals(bank)
    more_unseen = build_bank(BankConfig(BankCounts(3, 5, 4), 3, RANGES, 50), seed=11)
    train = lambda b: b.loc[b.split == "train", "text"].tolist()  # noqa: E731
    assert train(more_unseen) == train(bank)
    assert train(build_bank(BankConfig(BankCounts(3, 2, 4), 3, RANGES, 50), seed=12)) != train(bank)


def test_too_narrow_ranges_fail_with_reason():
    narrow = SamplerRanges(("x",), {"x": (1.0, 1.001)}, 10, 10, 0)
    with pytest.raises(BankError, match="too narrow"):
        build_bank(BankConfig(BankCounts(5, 1, 1), 1, narrow, 5), seed=0)
