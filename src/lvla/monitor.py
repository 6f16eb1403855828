"""Offline robust semantics ρ(s, φ) of every bank formula on every demonstration (stage ``monitor``).

Every trajectory is evaluated over the same episode of ``episode_steps`` samples. CRATE flights
end at rest inside their last target, so a shorter flight is extended by holding its final state
(the drone hovers where it arrived); ``formulas.max_horizon + 1 <= episode_steps`` (checked by the
params schema) so no bank formula ever reads past the episode.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyarrow as pa

from lvla.stl import robustness_backend

ROBUSTNESS_SCHEMA = pa.schema(
    [
        pa.field("traj_id", pa.int32(), nullable=False),
        pa.field("formula_id", pa.int32(), nullable=False),
        pa.field("rho", pa.float64(), nullable=False),
    ]
)


def episode_signals(positions: Sequence[np.ndarray], steps: int) -> np.ndarray:
    """(N, steps, 3) signals: each (n_i, 3) trajectory held at its last sample up to ``steps``."""
    out = np.empty((len(positions), steps, 3))
    for i, pos in enumerate(positions):
        if len(pos) > steps:
            raise ValueError(f"trajectory {i} has {len(pos)} samples, more than the episode's {steps}")
        out[i, : len(pos)] = pos
        out[i, len(pos) :] = pos[-1]
    return out


def robustness_matrix(
    signals: np.ndarray, texts: Sequence[str], names: Sequence[str], backend: str = "vectorized"
) -> np.ndarray:
    """ρ at t = 0, shape (N, F), with the chosen backend."""
    return robustness_backend(backend)(list(texts), signals, tuple(names))


def robustness_table(traj_ids: np.ndarray, formula_ids: np.ndarray, rho: np.ndarray) -> pa.Table:
    """Long format (traj_id, formula_id, rho), trajectory-major."""
    n, f = rho.shape
    return pa.table(
        {
            "traj_id": pa.array(np.repeat(np.asarray(traj_ids, dtype=np.int32), f)),
            "formula_id": pa.array(np.tile(np.asarray(formula_ids, dtype=np.int32), n)),
            "rho": pa.array(rho.ravel()),
        },
        schema=ROBUSTNESS_SCHEMA,
    )


def rtamt_spot_check(
    signals: np.ndarray,
    texts: Sequence[str],
    rho: np.ndarray,
    names: Sequence[str],
    pairs: int,
    rng: np.random.Generator,
) -> float:
    """Largest |ρ - ρ_rtamt| over ``pairs`` random (trajectory, formula) pairs (0 when pairs = 0)."""
    if pairs == 0 or rho.size == 0:
        return 0.0
    rows = rng.integers(0, rho.shape[0], size=pairs)
    cols = rng.integers(0, rho.shape[1], size=pairs)
    reference = robustness_backend("rtamt")
    worst = 0.0
    for col in np.unique(cols):
        picked = rows[cols == col]
        ref = reference([texts[col]], signals[picked], tuple(names))[:, 0]
        ours = rho[picked, col]
        same = (ours == ref) | (np.isinf(ours) & (ours == ref))
        worst = max(worst, float(np.max(np.where(same, 0.0, np.abs(ours - ref)))))
    return worst
