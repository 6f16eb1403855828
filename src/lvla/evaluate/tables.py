"""The rollouts table of stage ``eval@<method>``: one row per (entry, initial state), with its trajectory."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa

ROLLOUTS_SCHEMA = pa.schema(
    [
        pa.field("entry_id", pa.int32(), nullable=False),
        pa.field("split", pa.string(), nullable=False),
        pa.field("start", pa.int16(), nullable=False),
        pa.field("seed", pa.uint64(), nullable=False),
        pa.field("rho", pa.float64(), nullable=False),
        pa.field("stl_sat", pa.bool_(), nullable=False),
        pa.field("nl_task", pa.bool_(), nullable=False),
        pa.field("collision", pa.bool_(), nullable=False),
        pa.field("safe", pa.bool_(), nullable=False),
        pa.field("first_collision", pa.int32(), nullable=False),
        pa.field("trajectory", pa.list_(pa.list_(pa.float64(), 3)), nullable=False),
    ]
)


def rollouts_table(records: Sequence[dict]) -> pa.Table:
    """The per-rollout records as a table of ROLLOUTS_SCHEMA, sorted by (entry, start)."""
    frame = pd.DataFrame(records).sort_values(["entry_id", "start"]).reset_index(drop=True)
    columns = {f.name: frame[f.name].tolist() for f in ROLLOUTS_SCHEMA if f.name != "trajectory"}
    columns["trajectory"] = [np.asarray(t).tolist() for t in frame["trajectory"]]
    return pa.table(columns, schema=ROLLOUTS_SCHEMA)


def rollouts_path(folder: Path, method: str) -> Path:
    """Where stage ``eval@<method>`` writes its rollouts under the eval folder (dvc.yaml's outs, checked by a test)."""
    return Path(folder) / method / "rollouts.parquet"


def swapped_path(folder: Path, method: str) -> Path:
    """Where stage ``eval@<method>`` writes its swapped-formula rollouts (lvla.evaluate.counterfactual)."""
    return Path(folder) / method / "swapped.parquet"
