"""The evaluation entries of stage ``curate`` joined with the scenes and the bank: what a rollout needs."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lvla.artifacts import read_table
from lvla.curate.tables import ENTRIES_SCHEMA
from lvla.evaluate.rollout import Entry
from lvla.scenes.tables import Scenes
from lvla.seeds import derive_seed
from lvla.stl.tables import BANK_SCHEMA


def start_seeds(entry_seed: int, starts: int) -> tuple[int, ...]:
    """One seed per initial state, from the entry's own seed only, so every method meets the same disturbance
    and sampling noise on the same (entry, start): the comparisons between methods are paired."""
    return tuple(derive_seed(entry_seed, "eval", i) for i in range(starts))


def read_entries(entries: Path, scenes: Scenes, bank: Path) -> dict[int, list[Entry]]:
    """Every evaluation entry, grouped by warehouse, with its target boxes, formula text and per-start seeds."""
    rows = read_table(entries, ENTRIES_SCHEMA, "curate").to_pylist()
    formulas = read_table(bank, BANK_SCHEMA, "formulas", columns=["formula_id", "text"]).to_pandas()
    texts = dict(zip(formulas.formula_id, formulas.text, strict=True))
    per_env: dict[int, list[Entry]] = {}
    for row in rows:
        task, warehouse = scenes.task(row["env_id"], row["task_id"]), scenes.warehouses[row["env_id"]]
        targets = np.array([[warehouse.targets[i].lo, warehouse.targets[i].hi] for i in task.target_ids])
        starts = np.asarray(row["initial_states"], dtype=float)
        entry = Entry(
            row["entry_id"],
            row["split"],
            row["task_id"],
            texts[row["formula_id"]],
            task.instruction,
            targets,
            starts,
            start_seeds(row["seed"], len(starts)),
        )
        per_env.setdefault(row["env_id"], []).append(entry)
    return per_env
