"""A small word-level tokenizer for instructions and formula text; numbers are spelled digit by digit.

The vocabulary is fixed in code (no training, no download): special tokens, digits, the STL
syntax's symbols and keywords, the signal names, and the words of the task instructions (the
scene palette, asset kinds and instruction templates). Numbers become one token per digit and
one for the decimal point, so "x >= 12.5" reads ``x >= 1 2 . 5``: a threshold in a formula given
as text stays readable to the model. Unknown words map to ``<unk>``.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import torch

SPECIALS = ("<pad>", "<bos>", "<sep>", "<unk>")
PAD, BOS, SEP, UNK = range(4)
_SYMBOLS = (">=", "<=", "->", "(", ")", "[", "]", ":", ",", ".", "-", "&", "|", "!", "+")
_STL_WORDS = ("and", "or", "not", "implies", "eventually", "always", "until", "f", "g", "u")
_TASK_WORDS = (
    "fly to the top of then space above front return start pad and shelf crate pallet table a an in at near "
    "red blue green yellow orange purple white black cyan brown pink grey gray magenta"
).split()
_TOKEN = re.compile(r">=|<=|->|[A-Za-z_]+|\d|[^\sA-Za-z0-9]")


class Tokenizer:
    """Text to fixed-length id tensors; ``<bos>`` first, ``<sep>`` between an instruction and a formula."""

    def __init__(self, signals: Sequence[str] = ("x", "y", "z")) -> None:
        words = sorted({*_STL_WORDS, *_TASK_WORDS, *(s.lower() for s in signals)})
        self.vocab: tuple[str, ...] = (*SPECIALS, *(str(d) for d in range(10)), *_SYMBOLS, *words)
        self.index = {token: i for i, token in enumerate(self.vocab)}

    def __len__(self) -> int:
        return len(self.vocab)

    def tokens(self, text: str) -> list[str]:
        """The token strings of ``text`` (lower-cased words, single digits, symbols)."""
        return [t.lower() for t in _TOKEN.findall(text)]

    def ids(self, text: str, formula: str | None = None) -> list[int]:
        """``<bos>`` + instruction tokens (+ ``<sep>`` + formula tokens)."""
        out = [BOS] + [self.index.get(t, UNK) for t in self.tokens(text)]
        if formula is not None:
            out += [SEP] + [self.index.get(t, UNK) for t in self.tokens(formula)]
        return out

    def encode(
        self, texts: Sequence[str], max_len: int, formulas: Sequence[str] | None = None
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Ids (B, L) int64, right-padded to the longest text (L <= max_len), and the mask of real tokens.

        Raises ValueError naming the text when it does not fit: silently cutting a formula would
        change the requirement the policy is conditioned on.
        """
        rows = [self.ids(t, None if formulas is None else formulas[i]) for i, t in enumerate(texts)]
        longest = min(max_len, max((len(r) for r in rows), default=1))
        ids = torch.full((len(rows), longest), PAD, dtype=torch.long)
        for i, row in enumerate(rows):
            if len(row) > max_len:
                raise ValueError(f"text of {len(row)} tokens exceeds max_len={max_len}: {texts[i]!r}")
            ids[i, : len(row)] = torch.tensor(row)
        return ids, ids != PAD
