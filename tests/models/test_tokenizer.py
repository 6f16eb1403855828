"""The tokenizer: digits one by one, fixed vocabulary, no silent truncation."""

from __future__ import annotations

import pytest

from lvla.models.tokenizer import BOS, PAD, SEP, UNK, Tokenizer


def test_numbers_are_spelled_digit_by_digit():
    tok = Tokenizer()
    assert tok.tokens("x >= 12.5") == ["x", ">=", "1", "2", ".", "5"]
    assert tok.tokens("eventually[0:40](z <= -0.25)") == [
        "eventually",
        "[",
        "0",
        ":",
        "4",
        "0",
        "]",
        "(",
        "z",
        "<=",
        "-",
        "0",
        ".",
        "2",
        "5",
        ")",
    ]


def test_ids_and_padding():
    tok = Tokenizer()
    ids, mask = tok.encode(["fly to the red crate", "fly"], max_len=16, formulas=["x >= 1", "y <= 2"])
    assert ids.shape == (2, 10)  # padded to the longest: bos + 5 words + sep + 3 tokens
    assert ids[0, 0] == BOS and ids[0, 6] == SEP and ids[1, -1] == PAD
    assert mask.sum(dim=1).tolist() == [10, 6]
    assert tok.ids("fly to the zeppelin")[-1] == UNK
    assert len(tok) < 128


def test_too_long_text_is_refused_not_cut():
    with pytest.raises(ValueError, match="exceeds max_len=4"):
        Tokenizer().encode(["fly to the top of the red shelf"], max_len=4)
