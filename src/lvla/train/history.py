"""A training run's learning curve as a CSV file: one row per logged step, ``step`` first, then every logged
value in a fixed order, so ``dvc plots show`` and ``dvc plots diff`` read it as DVC's own plots do."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from lvla.artifacts import atomic_path


def write_history(rows: Sequence[dict[str, float]], path: Path | str) -> Path:
    """Write ``rows`` (each with a ``step``) atomically; the columns are ``step`` and the rest sorted by name."""
    frame = pd.DataFrame(list(rows))
    if frame.empty:
        raise ValueError("write_history: no logged steps (a run logs at least its last step)")
    columns = ["step", *sorted(c for c in frame.columns if c != "step")]
    with atomic_path(path) as tmp:
        frame[columns].to_csv(tmp, index=False, float_format="%.6g")
    return Path(path)
