"""The conditioning table: STL Sat with each entry's own formula beside STL Sat with another formula of its split.

Both columns are scored on the entry's own formula, over the same (entry, initial state) rollouts and seeds
(``lvla.evaluate.counterfactual``). The gap own − swapped is how much of a method's satisfaction comes from
reading φ; the STL-blind base is the control (its gap is 0 by construction).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from lvla.evaluate.metrics import conditioning
from lvla.report.tables import SPLIT_NAMES, SPLITS, markdown, method_name, write_text

TITLE = "Conditioning: STL Sat (%) given the entry's formula vs another formula of its split, scored on its own"
COLUMNS = ("STL Sat, own φ", "STL Sat, swapped φ", "gap (points)", "CI low", "CI high", "McNemar p")


def conditioning_frame(
    own: Mapping[str, pd.DataFrame], swapped: Mapping[str, pd.DataFrame], seed: int, resamples: int, level: float
) -> pd.DataFrame:
    """One row per (split, method) of ``own`` (method → rollouts), in split order then method order."""
    per = {m: conditioning(own[m], swapped[m], seed, resamples, level) for m in own}
    rows, index = [], []
    for split in SPLITS:
        for method, c in per.items():
            if split not in c:
                continue
            g = c[split]["gap"]
            rows.append([c[split]["stl_sat"], c[split]["swapped_stl_sat"], g["difference"], *g["ci"], g["mcnemar_p"]])
            index.append((SPLIT_NAMES[split], method_name(method)))
    return pd.DataFrame(rows, pd.MultiIndex.from_tuples(index, names=["split", "method"]), list(COLUMNS))


def write_conditioning(frame: pd.DataFrame, folder: Path) -> list[Path]:
    """``conditioning.md`` and ``conditioning.csv`` under ``folder`` (ours only: the paper has no such table)."""
    md, csv = Path(folder) / "conditioning.md", Path(folder) / "conditioning.csv"
    shown = frame.assign(**{COLUMNS[-1]: frame[COLUMNS[-1]].map(lambda p: f"{p:.3g}")})  # p < 0.005 is not 0.00
    write_text(f"**{TITLE}**\n\n" + markdown(shown), md)
    write_text(frame.reset_index().to_csv(index=False, float_format="%.6g"), csv)
    return [md, csv]
