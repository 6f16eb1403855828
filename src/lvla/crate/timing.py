"""Time allocation Δ_q = T w_q / Σ_p w_p, with the target arrival knots on the 10 Hz sample grid.

The trajectories are delivered as 10 Hz samples, and condition 3 (ordered reach) is checked at
that resolution. Arrival in the inner target box G̃_k happens exactly at the knot τ_k, so the
knots at which targets are reached are moved to the nearest sample time (each leg keeps at least
one sample period) and the boxes of each leg share the leg's time in proportion to their weights.
T itself is the last such knot, hence a whole number of sample periods, never above T_max.
"""

from __future__ import annotations

import numpy as np


def duration_weights(lengths: np.ndarray, rng: np.random.Generator, kappa: float | None) -> np.ndarray:
    """w: the segment lengths ℓ_q by default, or w ~ Dir(κ ℓ̄) with ℓ̄ = ℓ / Σ ℓ."""
    if kappa is None:
        return np.asarray(lengths, dtype=float)
    return rng.dirichlet(kappa * lengths / lengths.sum())


def allocate(weights: np.ndarray, leg_ends: tuple[int, ...], total: float, rate_hz: float, t_max: float) -> np.ndarray:
    """Durations (M,) summing to T ≈ ``total`` with every leg-end knot on the 1/rate_hz grid."""
    step = 1.0 / rate_hz
    weights = np.asarray(weights, dtype=float)
    knots = total * np.cumsum(weights) / weights.sum()
    ends = np.asarray(leg_ends)
    ticks = [int(t) for t in np.rint(knots[ends] / step)]
    for i in range(len(ticks)):  # each leg keeps at least one sample period
        ticks[i] = max(ticks[i], (ticks[i - 1] if i else 0) + 1)
    ticks[-1] = min(ticks[-1], int(np.floor(t_max * rate_hz + 1e-9)))
    if len(ticks) > 1 and ticks[-1] <= ticks[-2]:
        raise ValueError(f"{len(ticks)} legs do not fit in T_max = {t_max} s at {rate_hz} Hz")
    durations = np.empty_like(weights)
    first, start_time = 0, 0.0
    for end, tick in zip(ends, ticks, strict=True):
        leg = slice(first, end + 1)
        durations[leg] = (tick * step - start_time) * weights[leg] / weights[leg].sum()
        first, start_time = end + 1, tick * step
    return durations
