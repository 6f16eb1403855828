"""The robustness table of stage ``monitor``: ρ(s, φ) of every (trajectory, bank formula), long format."""

from __future__ import annotations

import numpy as np
import pyarrow as pa

ROBUSTNESS_SCHEMA = pa.schema(
    [
        pa.field("traj_id", pa.int32(), nullable=False),
        pa.field("formula_id", pa.int32(), nullable=False),
        pa.field("rho", pa.float64(), nullable=False),
    ]
)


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
