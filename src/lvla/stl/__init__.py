"""Signal Temporal Logic: syntax tree, rtamt-syntax parser/printer, robust semantics, templates."""

from lvla.stl.parser import STLSyntaxError, parse, to_text
from lvla.stl.robustness import robustness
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
    horizon,
)

__all__ = [
    "Always",
    "And",
    "Eventually",
    "Formula",
    "Implies",
    "Not",
    "Or",
    "Predicate",
    "STLSyntaxError",
    "Until",
    "horizon",
    "parse",
    "robustness",
    "to_text",
]
