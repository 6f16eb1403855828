"""Parser and printer for STL in rtamt's text syntax.

The printer fully parenthesises operands, so rtamt reads every printed formula the same
way, and ``parse(to_text(f)) == f``. The parser accepts rtamt's spellings
(``and``/``&``, ``or``/``|``, ``not``/``!``, ``implies``/``->``, ``eventually``/``F``,
``always``/``G``, ``until``/``U``) with rtamt's precedence, lowest first:
implies < or < and < until < unary (not, F, G); binary operators associate to the left.
Predicates are ``signal <= c`` or ``signal >= c``; bounds are integer steps ``[a:b]``.
Malformed text raises one :class:`STLSyntaxError` naming the position and what was expected.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable
from typing import NamedTuple

from lvla.errors import LvlaError
from lvla.stl.syntax import (
    Always,
    And,
    Eventually,
    Formula,
    Implies,
    Not,
    Or,
    Predicate,
    Until,
    depth,
)

MAX_DEPTH = 64  # deeper trees are refused: every consumer of the tree recurses over it

# Words rtamt reserves (checked against rtamt 0.4.10): they cannot name a signal.
RESERVED = frozenset(
    (
        "not and or iff implies xor rise fall always eventually until unless historically once since next prev "
        "F G U W H O S X Y true false TRUE FALSE abs sqrt exp pow s ms us ns ps topic import input output internal "
        "const real float long complex int bool assertion specification from time"
    ).split()
)
_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")

_TOKEN = re.compile(
    r"""(?P<ws>\s+)
      | (?P<num>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?)
      | (?P<word>[A-Za-z_][A-Za-z0-9_]*)
      | (?P<sym>>=|<=|->|[()\[\]:,&|!<>=-])
      | (?P<bad>.)""",
    re.VERBOSE | re.DOTALL,
)
_KEYWORDS = {
    "and": "and",
    "&": "and",
    "or": "or",
    "|": "or",
    "not": "not",
    "!": "not",
    "implies": "implies",
    "->": "implies",
    "eventually": "eventually",
    "F": "eventually",
    "always": "always",
    "G": "always",
    "until": "until",
    "U": "until",
}


class STLSyntaxError(LvlaError, ValueError):
    """Malformed formula text: the position (0-based character index) and what was expected."""

    def __init__(self, text: str, position: int, message: str) -> None:
        self.text, self.position = text, position
        pointer = " " * position + "^"
        super().__init__(f"formula text at position {position}: {message}\n  {text}\n  {pointer}")


def check_signal_name(name: str) -> None:
    """Refuse a signal name that rtamt could not read as a variable."""
    if not isinstance(name, str) or not _IDENT.match(name):
        raise ValueError(f"signal name {name!r} must match [A-Za-z_][A-Za-z0-9_]*")
    if name in RESERVED:
        raise ValueError(f"signal name {name!r} is a reserved word of the STL syntax")


class _Tok(NamedTuple):
    kind: str  # num | word | sym | kw | end
    text: str
    pos: int


def _tokenize(text: str) -> list[_Tok]:
    toks = []
    for m in _TOKEN.finditer(text):
        kind = m.lastgroup
        if kind == "ws":
            continue
        if kind == "bad":
            raise STLSyntaxError(text, m.start(), f"unexpected character {m.group()!r}")
        word = m.group()
        keyword = _KEYWORDS.get(word)
        toks.append(_Tok("kw", keyword, m.start()) if keyword else _Tok(kind, word, m.start()))
    toks.append(_Tok("end", "", len(text)))
    return toks


class _Parser:
    def __init__(self, text: str, signals: tuple[str, ...] | None) -> None:
        self.text, self.signals = text, signals
        self.toks = _tokenize(text)
        self.i = 0
        self.depth = 0

    # -- helpers -------------------------------------------------------------------------------
    @property
    def tok(self) -> _Tok:
        return self.toks[self.i]

    def fail(self, expected: str, tok: _Tok | None = None) -> STLSyntaxError:
        tok = tok or self.tok
        found = "end of text" if tok.kind == "end" else repr(tok.text)
        return STLSyntaxError(self.text, tok.pos, f"expected {expected}, found {found}")

    def take(self, kind: str, text: str | None = None) -> _Tok | None:
        tok = self.toks[self.i]
        if tok.kind == kind and (text is None or tok.text == text):
            self.i += 1
            return tok
        return None

    def expect(self, kind: str, text: str, expected: str) -> _Tok:
        tok = self.take(kind, text)
        if tok is None:
            raise self.fail(expected)
        return tok

    # -- grammar -------------------------------------------------------------------------------
    def formula(self) -> Formula:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise STLSyntaxError(self.text, self.tok.pos, f"formula nested deeper than {MAX_DEPTH} levels")
        node = self.binary(1)
        self.depth -= 1
        return node

    # Binding power of each binary operator (higher binds tighter); all associate to the left.
    _BINDING = {"implies": 1, "or": 2, "and": 3, "until": 4}
    _NODES = {"implies": Implies, "or": Or, "and": And}

    def binary(self, min_power: int) -> Formula:
        """Precedence climbing over the binary operators."""
        left = self.unary()
        while True:
            tok = self.toks[self.i]
            power = self._BINDING.get(tok.text, 0) if tok.kind == "kw" else 0
            if power < min_power or power == 0:
                return left
            self.i += 1
            if tok.text == "until":
                a, b = self.interval()
                left = Until(a, b, left, self.binary(power + 1))
            else:
                left = self._NODES[tok.text](left, self.binary(power + 1))

    def unary(self) -> Formula:
        if self.take("kw", "not"):
            return Not(self.nested(self.unary))
        for word, node in (("eventually", Eventually), ("always", Always)):
            if self.take("kw", word):
                a, b = self.interval()
                return node(a, b, self.nested(self.unary))
        return self.primary()

    def nested(self, rule: Callable[[], Formula]) -> Formula:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise STLSyntaxError(self.text, self.tok.pos, f"formula nested deeper than {MAX_DEPTH} levels")
        node = rule()
        self.depth -= 1
        return node

    def primary(self) -> Formula:
        if self.take("sym", "("):
            node = self.formula()
            self.expect("sym", ")", "')'")
            return node
        if self.tok.kind == "word":
            return self.predicate()
        raise self.fail("a predicate such as 'x >= 1.0', '(', 'not', 'eventually[a:b]' or 'always[a:b]'")

    def predicate(self) -> Predicate:
        name = self.take("word")
        assert name is not None
        if self.signals is not None and name.text not in self.signals:
            raise STLSyntaxError(
                self.text, name.pos, f"unknown signal {name.text!r}; the vocabulary is {', '.join(self.signals)}"
            )
        op_tok = self.tok
        if op_tok.kind != "sym" or op_tok.text not in ("<=", ">="):
            raise self.fail("'<=' or '>=' after the signal name (strict and equality comparisons are not supported)")
        self.i += 1
        sign = -1.0 if self.take("sym", "-") else 1.0
        num = self.take("num")
        if num is None:
            raise self.fail("a numeric threshold")
        value = sign * float(num.text)
        if not math.isfinite(value):
            raise STLSyntaxError(self.text, num.pos, f"threshold {num.text!r} is not a finite number")
        return Predicate(name.text, op_tok.text, value)  # type: ignore[arg-type]

    def interval(self) -> tuple[int, int]:
        self.expect("sym", "[", "'[' opening the time bounds [a:b]")
        a = self.step("the lower time bound (an integer number of steps)")
        if not (self.take("sym", ":") or self.take("sym", ",")):
            raise self.fail("':' between the time bounds")
        b_tok = self.tok
        b = self.step("the upper time bound (an integer number of steps)")
        self.expect("sym", "]", "']' closing the time bounds")
        if a > b:
            raise STLSyntaxError(self.text, b_tok.pos, f"time bounds must satisfy a <= b, got [{a}:{b}]")
        return a, b

    def step(self, expected: str) -> int:
        tok = self.tok
        if tok.kind != "num" or not tok.text.isdigit():
            raise self.fail(expected)
        self.i += 1
        return int(tok.text)


def parse(text: str, signals: Iterable[str] | None = None) -> Formula:
    """Parse rtamt-syntax text into a :data:`Formula`; ``signals`` restricts the vocabulary."""
    if not isinstance(text, str):
        raise TypeError(f"formula text must be a str, got {type(text).__name__}")
    parser = _Parser(text, tuple(signals) if signals is not None else None)
    node = parser.formula()
    if parser.tok.kind != "end":
        raise parser.fail("an operator ('and', 'or', 'implies', 'until[a:b]') or the end of the formula")
    if depth(node) > MAX_DEPTH:  # long operator chains nest to the left without recursing here
        raise STLSyntaxError(text, 0, f"formula nested deeper than {MAX_DEPTH} levels")
    return node


def _num(value: float) -> str:
    # repr is the shortest text that reads back to the same float, so thresholds round-trip exactly.
    return repr(float(value))


def to_text(f: Formula) -> str:
    """The formula in rtamt's syntax, every operand parenthesised."""
    match f:
        case Predicate(signal, op, c):
            return f"{signal} {op} {_num(c)}"
        case Not(child):
            return f"not({to_text(child)})"
        case And(left, right):
            return f"({to_text(left)}) and ({to_text(right)})"
        case Or(left, right):
            return f"({to_text(left)}) or ({to_text(right)})"
        case Implies(left, right):
            return f"({to_text(left)}) implies ({to_text(right)})"
        case Eventually(a, b, child):
            return f"eventually[{a}:{b}]({to_text(child)})"
        case Always(a, b, child):
            return f"always[{a}:{b}]({to_text(child)})"
        case Until(a, b, left, right):
            return f"({to_text(left)}) until[{a}:{b}] ({to_text(right)})"
    raise TypeError(f"not an STL formula node: {f!r}")
