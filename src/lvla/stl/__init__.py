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
    "robustness_backend",
    "to_text",
]


def robustness_backend(name: str):  # noqa: ANN201 (a robustness function)
    """The robustness function of a monitor backend: ``vectorized`` (default) or ``rtamt`` (the reference)."""
    if name == "vectorized":
        return robustness
    if name == "rtamt":
        from lvla.stl.rtamt_backend import robustness_rtamt

        return robustness_rtamt
    raise ValueError(f"unknown robustness backend {name!r}; choose 'vectorized' or 'rtamt'")
