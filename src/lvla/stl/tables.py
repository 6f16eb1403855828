"""The formula bank table of stage ``formulas``: schema, split names and per-split summaries."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pyarrow as pa

SPLITS = ("train", "unseen_parameter", "unseen_structure")

BANK_SCHEMA = pa.schema(
    [
        pa.field("formula_id", pa.int32(), nullable=False),
        pa.field("text", pa.string(), nullable=False),
        pa.field("structure_id", pa.int16(), nullable=False),
        pa.field("template", pa.string(), nullable=False),
        pa.field("split", pa.string(), nullable=False),
        pa.field("horizon", pa.int32(), nullable=False),
        pa.field("n_nodes", pa.int16(), nullable=False),
    ]
)


def split_counts(bank: pd.DataFrame) -> dict[str, int]:
    """Formulas per split (every split present, zero when empty)."""
    counts = bank["split"].value_counts()
    return {split: int(counts.get(split, 0)) for split in SPLITS}


def structures_of(bank: pd.DataFrame, split: str) -> np.ndarray:
    """Sorted distinct structure ids of one split."""
    return np.unique(bank.loc[bank["split"] == split, "structure_id"].to_numpy())
