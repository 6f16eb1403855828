"""The inputs of encoder pre-training: S_pre joined with the formula texts and the episodes ρ was computed on."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays
from lvla.curate.tables import PRETRAIN_SCHEMA
from lvla.errors import ArtifactError
from lvla.monitor.episodes import episode_signals
from lvla.stl.tables import BANK_SCHEMA


def read_pretrain_inputs(
    pretrain: Path, bank: Path, trajectories: Path, steps: int
) -> tuple[pd.DataFrame, dict[int, str], np.ndarray]:
    """S_pre with a ``traj_index`` column, the referenced formula texts, and the (N, steps, 3) episodes."""
    pairs = read_table(pretrain, PRETRAIN_SCHEMA, "curate").to_pandas()
    table = read_table(bank, BANK_SCHEMA, "formulas", columns=["formula_id", "text"]).to_pandas()
    texts = dict(zip(table["formula_id"].astype(int), table["text"], strict=True))
    missing = sorted(set(pairs["formula_id"].astype(int)) - set(texts))
    if missing:
        raise ArtifactError(f"{pretrain} references formulas missing from {bank}: {missing[:10]}; rerun curate")
    flights = read_table(trajectories, TRAJECTORIES_SCHEMA, "crate", columns=["traj_id", "position"])
    lookup = {int(t): row for row, t in enumerate(flights.column("traj_id").to_numpy())}
    wanted = np.unique(pairs["traj_id"].to_numpy())  # sorted: traj_index below is a searchsorted position
    absent = [int(t) for t in wanted if int(t) not in lookup]
    if absent:
        raise ArtifactError(f"{pretrain} trajectories missing from {trajectories}: {absent[:10]}; rerun curate")
    rows = np.array([lookup[int(t)] for t in wanted], dtype=np.int64)
    signals = episode_signals(column_arrays(flights.take(rows), "position"), steps)  # stage monitor's episodes
    pairs = pairs.assign(traj_index=np.searchsorted(wanted, pairs["traj_id"].to_numpy()))
    return pairs, {f: texts[f] for f in sorted(set(pairs["formula_id"].astype(int)))}, signals


def finite(metrics: Mapping[str, float]) -> dict[str, float | None]:
    """JSON-safe metrics: NaN or infinite values (e.g. an undefined Spearman) become null."""
    return {k: (float(v) if math.isfinite(v) else None) for k, v in metrics.items()}
