"""ρ of every formula on every episode with the chosen backend, and the spot check against rtamt."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lvla.errors import LvlaError
from lvla.stl.backends import robustness_backend


class RobustnessMismatch(LvlaError):
    """The vectorized monitor disagrees with rtamt on a spot check (a bug in lvla.stl.robustness)."""


def robustness_matrix(
    signals: np.ndarray, texts: Sequence[str], names: Sequence[str], backend: str = "vectorized"
) -> np.ndarray:
    """ρ at t = 0, shape (N, F), with the chosen backend."""
    return robustness_backend(backend)(list(texts), signals, tuple(names))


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


TOLERANCE = 1e-9  # largest allowed |ρ - ρ_rtamt|


def require_rtamt_agreement(worst: float, tolerance: float = TOLERANCE) -> None:
    """Raise :class:`RobustnessMismatch` when the spot check's largest difference exceeds ``tolerance``."""
    if worst > tolerance:
        raise RobustnessMismatch(
            f"monitor: robustness differs from rtamt by {worst:.3g} > {tolerance} on a spot check, so "
            "lvla.stl.robustness is wrong for some formula; set monitor.backend: rtamt to use the reference"
        )
