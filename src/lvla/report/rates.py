"""Every method's rates per split as one long table, the file `dvc plots` draws (``reports/plots/rates.csv``).

The report's own tables give the paper's methods in the paper's layout; this file gives all of them, one row per
(method, split), so ``dvc plots show`` draws STL Sat and NL task side by side and ``dvc plots diff`` compares them
between two runs.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from lvla.report.tables import SPLIT_NAMES, SPLITS, method_name, write_text

COLUMNS = ("method", "split", "stl_sat", "nl_task", "collision")


def rates_frame(metrics: Mapping[str, Mapping[str, Mapping[str, float]]]) -> pd.DataFrame:
    """One row per method (in ``metrics``' order) and split it was evaluated on: the paper's method name, the
    split's name and its STL Sat, NL task and collision rates (%)."""
    rows = [
        {
            "method": method_name(method),
            "split": SPLIT_NAMES[split],
            **{rate: float(per[split][rate]) for rate in COLUMNS[2:]},
        }
        for method, per in metrics.items()
        for split in SPLITS
        if split in per
    ]
    return pd.DataFrame(rows, columns=list(COLUMNS))


def write_rates(frame: pd.DataFrame, path: Path) -> Path:
    write_text(frame.to_csv(index=False, float_format="%.4f"), path)  # atomic, as the report's other tables
    return path
