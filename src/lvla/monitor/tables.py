"""The robustness table of stage ``monitor``: ρ(s, φ) of every (trajectory, bank formula), long format.

ρ is stored rounded to :data:`RHO_DECIMALS` decimals (nanometres). Exact CRATE optima sit exactly on the
boxes that some formulas' thresholds come from, so many ρ are exactly 0 or exactly ε⁺ in real arithmetic
and ±1e-15 in floating point, the sign set by the last bits of a BLAS kernel. Every later rule compares ρ
with 0 or ε (curate's C⁺/C⁻, the entries' satisfied fraction, E_STL's sign targets): rounded, such a tie is
the same number on every CPU, while no real difference between two trajectories is lost.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa

RHO_DECIMALS = 9  # metres: far below any trajectory difference, far above rounding (1e-15 m)

ROBUSTNESS_SCHEMA = pa.schema(
    [
        pa.field("traj_id", pa.int32(), nullable=False),
        pa.field("formula_id", pa.int32(), nullable=False),
        pa.field("rho", pa.float64(), nullable=False),
    ]
)


def robustness_table(traj_ids: np.ndarray, formula_ids: np.ndarray, rho: np.ndarray) -> pa.Table:
    """Long format (traj_id, formula_id, rho), trajectory-major; ρ rounded to :data:`RHO_DECIMALS` decimals."""
    n, f = rho.shape
    return pa.table(
        {
            "traj_id": pa.array(np.repeat(np.asarray(traj_ids, dtype=np.int32), f)),
            "formula_id": pa.array(np.tile(np.asarray(formula_ids, dtype=np.int32), n)),
            "rho": pa.array(np.round(rho.ravel(), RHO_DECIMALS) + 0.0),  # + 0.0: -0.0 is stored as 0.0
        },
        schema=ROBUSTNESS_SCHEMA,
    )
