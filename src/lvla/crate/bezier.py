"""Bézier pieces of CRATE: Bernstein basis, derivative control points, the snap matrix.

A segment of degree d over duration Δ is r(t) = Σ_i β_{i,d}(t/Δ) c_i. Its o-th derivative is a
Bézier curve of degree d-o with control points c^(o)_i = d!/(d-o)! Δ^{-o} (∇^o c)_i, so bounds on
those control points bound the derivative everywhere (convex hull). The minimum-snap cost of one
segment is Δ^{-7} (D c)ᵀ Ḡ (D c) with D = d!/(d-4)! ∇^4 and Ḡ the Gram matrix of the degree
d-4 Bernstein basis (Appendix "Snap-matrix reduction").
"""

from __future__ import annotations

from functools import cache
from math import comb, factorial

import numpy as np


@cache
def difference_matrix(d: int, order: int) -> np.ndarray:
    """∇^order: the (d+1-order, d+1) forward-difference matrix, (∇^o c)_i = Σ_k (-1)^(o-k) C(o,k) c_{i+k}."""
    rows = d + 1 - order
    out = np.zeros((rows, d + 1))
    for i in range(rows):
        for k in range(order + 1):
            out[i, i + k] = (-1) ** (order - k) * comb(order, k)
    out.setflags(write=False)
    return out


def derivative_matrix(d: int, order: int, duration: float) -> np.ndarray:
    """Map from control points c (d+1) to the control points of the order-th derivative (d+1-order)."""
    return factorial(d) / factorial(d - order) / duration**order * difference_matrix(d, order)


@cache
def bernstein_gram(n: int) -> np.ndarray:
    """Ḡ_ij = ∫_0^1 β_{i,n} β_{j,n} du = C(n,i) C(n,j) / (C(2n, i+j) (2n+1))."""
    out = np.array(
        [[comb(n, i) * comb(n, j) / (comb(2 * n, i + j) * (2 * n + 1)) for j in range(n + 1)] for i in range(n + 1)]
    )
    out.setflags(write=False)
    return out


@cache
def snap_matrix_unit(d: int) -> np.ndarray:
    """Dᵀ Ḡ D for a unit-duration segment; the snap cost of duration Δ is Δ^{-7} cᵀ (Dᵀ Ḡ D) c."""
    if d < 4:
        raise ValueError(f"minimum snap needs degree >= 4, got {d}")
    diff = factorial(d) / factorial(d - 4) * difference_matrix(d, 4)
    out = diff.T @ bernstein_gram(d - 4) @ diff
    out.setflags(write=False)
    return out


def snap_matrix(d: int, duration: float) -> np.ndarray:
    """Q_q = Δ^{-7} Dᵀ Ḡ D."""
    return snap_matrix_unit(d) / duration**7


def bernstein(d: int, u: np.ndarray) -> np.ndarray:
    """Bernstein basis values, shape (len(u), d+1), for parameters u in [0, 1]."""
    u = np.asarray(u, dtype=float)[:, None]
    i = np.arange(d + 1)[None, :]
    coeff = np.array([comb(d, k) for k in range(d + 1)], dtype=float)[None, :]
    return coeff * u**i * (1.0 - u) ** (d - i)


def midpoint_weights(d: int) -> np.ndarray:
    """β_{1/2}: r(Δ/2) = β_{1/2}ᵀ c, i.e. C(d,i) / 2^d."""
    return np.array([comb(d, i) for i in range(d + 1)], dtype=float) / 2.0**d


def evaluate(control_points: np.ndarray, durations: np.ndarray, times: np.ndarray, order: int = 0) -> np.ndarray:
    """The spline (or its order-th derivative) at ``times``.

    Args:
        control_points: (M, d+1, 3) control points of the M segments.
        durations: (M,) segment durations Δ_q, in seconds.
        times: (K,) times in [0, Σ Δ_q].

    Returns:
        (K, 3) values.
    """
    n_seg, n_ctrl, _ = control_points.shape
    d = n_ctrl - 1
    knots = np.concatenate([[0.0], np.cumsum(durations)])
    seg = np.clip(np.searchsorted(knots, times, side="right") - 1, 0, n_seg - 1)
    u = np.clip((times - knots[seg]) / durations[seg], 0.0, 1.0)
    out = np.empty((len(times), 3))
    for q in np.unique(seg):
        mask = seg == q
        pts = control_points[q]
        if order:
            pts = derivative_matrix(d, order, durations[q]) @ pts
        out[mask] = bernstein(d - order, u[mask]) @ pts
    return out
