"""Parser and printer: round trip, rtamt compatibility, errors."""

from __future__ import annotations

import contextlib

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lvla.stl.parser import MAX_DEPTH, STLSyntaxError, check_signal_name, parse, to_text
from lvla.stl.syntax import Always, And, Eventually, Implies, Not, Or, Predicate, Until
from tests.stl.strategies import formulas

X2 = Predicate("x", ">=", 2.0)
Y1 = Predicate("y", "<=", 1.0)
Z3 = Predicate("z", ">=", 3.0)


@given(formulas())
def test_parse_inverts_print(f):
    assert parse(to_text(f)) == f


@pytest.mark.parametrize(
    ("text", "tree"),
    [
        ("x >= 2", X2),
        ("x>=2.0", X2),
        ("y <= 1.", Y1),
        ("x >= -1.5", Predicate("x", ">=", -1.5)),
        ("x >= 1e-05", Predicate("x", ">=", 1e-05)),
        ("x >= .5", Predicate("x", ">=", 0.5)),
        ("not x >= 2", Not(X2)),
        ("!(x >= 2)", Not(X2)),
        ("x >= 2 and y <= 1", And(X2, Y1)),
        ("x >= 2 & y <= 1", And(X2, Y1)),
        ("x >= 2 | y <= 1", Or(X2, Y1)),
        ("x >= 2 -> y <= 1", Implies(X2, Y1)),
        ("F[0:5](x >= 2)", Eventually(0, 5, X2)),
        ("eventually[0,5] x >= 2", Eventually(0, 5, X2)),
        ("G[2:4] y <= 1", Always(2, 4, Y1)),
        ("x >= 2 U[1:3] y <= 1", Until(1, 3, X2, Y1)),
        ("x >= 2 until[1:3] y <= 1", Until(1, 3, X2, Y1)),
        # precedence, as rtamt: implies < or < and < until < unary; left associative
        ("x >= 2 and y <= 1 or z >= 3", Or(And(X2, Y1), Z3)),
        ("x >= 2 or y <= 1 and z >= 3", Or(X2, And(Y1, Z3))),
        ("not x >= 2 and y <= 1", And(Not(X2), Y1)),
        ("x >= 2 and y <= 1 until[0:3] z >= 3", And(X2, Until(0, 3, Y1, Z3))),
        ("x >= 2 U[0:3] y <= 1 U[0:2] z >= 3", Until(0, 2, Until(0, 3, X2, Y1), Z3)),
        ("x >= 2 implies y <= 1 implies z >= 3", Implies(Implies(X2, Y1), Z3)),
        ("x >= 2 or y <= 1 implies z >= 3", Implies(Or(X2, Y1), Z3)),
        ("F[0:2] x >= 2 U[0:3] y <= 1", Until(0, 3, Eventually(0, 2, X2), Y1)),
        ("F[0:2] x >= 2 and y <= 1", And(Eventually(0, 2, X2), Y1)),
    ],
)
def test_parse_examples(text, tree):
    assert parse(text) == tree


def test_printer_output_is_rtamt_syntax():
    f = And(Eventually(0, 5, X2), Until(1, 3, Not(Y1), Implies(Z3, Or(X2, Y1))))
    assert to_text(f) == (
        "(eventually[0:5](x >= 2.0)) and ((not(y <= 1.0)) until[1:3] ((z >= 3.0) implies ((x >= 2.0) or (y <= 1.0))))"
    )


@pytest.mark.parametrize(
    ("text", "position", "expected"),
    [
        ("", 0, "expected a predicate"),
        ("x >= ", 5, "expected a numeric threshold"),
        ("x > 2", 2, "expected '<=' or '>='"),
        ("x == 2", 2, "expected '<=' or '>='"),
        ("F[0:5 x >= 2", 6, "expected ']'"),
        ("F[5:2](x >= 2)", 4, "a <= b"),
        ("F[0.5:2](x >= 2)", 2, "lower time bound"),
        ("F(x >= 2)", 1, "expected '['"),
        ("(x >= 2", 7, "expected ')'"),
        ("x >= 2 y <= 1", 7, "expected an operator"),
        ("x >= 2 and", 10, "expected a predicate"),
        ("x >= 1e999", 5, "not a finite number"),
        ("x >= 2 # y", 7, "unexpected character '#'"),
        ("w >= 1", 0, "unknown signal 'w'; the vocabulary is x, y, z"),
    ],
)
def test_errors_name_position_and_expectation(text, position, expected):
    with pytest.raises(STLSyntaxError) as err:
        parse(text, signals=("x", "y", "z"))
    assert err.value.position == position
    assert expected in str(err.value)
    assert f"position {position}" in str(err.value)


def test_deep_nesting_is_a_syntax_error_not_a_crash():
    with pytest.raises(STLSyntaxError, match="nested deeper"):
        parse("(" * 500 + "x >= 1" + ")" * 500)
    with pytest.raises(STLSyntaxError, match="nested deeper"):
        parse(" and ".join(["x >= 1"] * (MAX_DEPTH + 5)))
    with pytest.raises(STLSyntaxError, match="nested deeper"):
        parse("not " * 1000 + "x >= 1")


@settings(max_examples=400)
@given(st.text(alphabet=st.sampled_from(list("xyzFGU()[]:,&|!<>=-.0123456789 eandortvlywsimp")), max_size=40))
def test_no_string_crashes_the_parser(text):
    with contextlib.suppress(STLSyntaxError):
        parse(text, signals=("x", "y", "z"))


@given(st.text(max_size=30))
def test_no_unicode_string_crashes_the_parser(text):
    with contextlib.suppress(STLSyntaxError):
        parse(text)


@pytest.mark.parametrize("name", ["x", "speed", "_p1", "previous"])
def test_valid_signal_names(name):
    check_signal_name(name)


@pytest.mark.parametrize("name", ["and", "F", "time", "1x", "x-y", ""])
def test_reserved_or_malformed_signal_names(name):
    with pytest.raises(ValueError):
        check_signal_name(name)
