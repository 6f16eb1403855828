"""The monitor's robustness backends: the exact vectorized semantics, or rtamt itself (the reference)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from lvla.stl.robustness import robustness

Robustness = Callable[..., np.ndarray]


def robustness_backend(name: str) -> Robustness:
    """The robustness function of a monitor backend: ``vectorized`` (default) or ``rtamt`` (the reference)."""
    if name == "vectorized":
        return robustness
    if name == "rtamt":
        from lvla.stl.rtamt_backend import robustness_rtamt

        return robustness_rtamt
    raise ValueError(f"unknown robustness backend {name!r}; choose 'vectorized' or 'rtamt'")
