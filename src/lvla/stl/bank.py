"""The candidate formula bank Φ and the evaluation formula sets, as one table.

Splits:
* ``train``: the bank Φ proper, sampled from the training structures (post-training and
  encoder pre-training draw from it);
* ``unseen_parameter``: fresh parameters on every training structure, none equal to a
  ``train`` formula;
* ``unseen_structure``: formulas of the held-out structures only.

Each formula's random stream is derived from (seed, split, structure, index), so changing
one split's count leaves the others' formulas unchanged.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa

from lvla.errors import ParamsError
from lvla.seeds import rng_for
from lvla.stl.parser import to_text
from lvla.stl.syntax import Formula, horizon, size
from lvla.stl.tables import BANK_SCHEMA
from lvla.stl.templates import STRUCTURES, SamplerRanges, Structure, held_out_structures, sample_formula


class BankError(ParamsError):
    """The sampler could not produce the requested distinct formulas."""


@dataclass(frozen=True)
class BankCounts:
    """Formulas per structure for each split."""

    train: int
    unseen_parameter: int
    unseen_structure: int


@dataclass(frozen=True)
class BankConfig:
    """The bank Φ and the evaluation formula sets: counts, held-out structures, the sampler's ranges."""

    counts: BankCounts
    held_out_structures: int  # structures of the Unseen Structure split
    ranges: SamplerRanges
    max_attempts: int  # redraws per formula to keep every formula distinct

    @classmethod
    def from_params(cls, formulas: Any, signals: Sequence[str]) -> BankConfig:
        """From the ``formulas`` params section and the vocabulary ``stl.signals``."""
        f = formulas
        ranges = SamplerRanges(tuple(signals), dict(f.thresholds), f.max_horizon, f.min_window, f.threshold_decimals)
        counts = BankCounts(f.per_structure.train, f.per_structure.unseen_parameter, f.per_structure.unseen_structure)
        return cls(counts, f.held_out_structures, ranges, f.max_attempts)


def build_bank(cfg: BankConfig, seed: int) -> pd.DataFrame:
    """Sample the bank; one row per formula, columns as :data:`BANK_SCHEMA`."""
    counts, ranges, max_attempts = cfg.counts, cfg.ranges, cfg.max_attempts
    held_out = set(held_out_structures(cfg.held_out_structures, rng_for(seed, "formulas", "held_out")))
    training = [s for s in STRUCTURES if s.id not in held_out]
    plan = [
        ("train", training, counts.train),
        ("unseen_parameter", training, counts.unseen_parameter),
        ("unseen_structure", [s for s in STRUCTURES if s.id in held_out], counts.unseen_structure),
    ]
    rows: list[dict] = []
    taken: set[str] = set()  # texts already in the table: every formula is distinct across splits
    for split, structures, per_structure in plan:
        for structure in structures:
            for k in range(per_structure):
                rng = rng_for(seed, "formulas", split, structure.id, k)
                text, tree = _draw_distinct(structure, ranges, rng, taken, max_attempts, split)
                taken.add(text)
                rows.append(
                    {
                        "formula_id": len(rows),
                        "text": text,
                        "structure_id": structure.id,
                        "template": structure.name,
                        "split": split,
                        "horizon": horizon(tree),
                        "n_nodes": size(tree),
                    }
                )
    if not rows:
        raise BankError("the bank is empty: every per-structure count is zero")
    return pa.Table.from_pylist(rows, schema=BANK_SCHEMA).to_pandas()


def _draw_distinct(
    structure: Structure,
    ranges: SamplerRanges,
    rng: np.random.Generator,
    taken: set[str],
    max_attempts: int,
    split: str,
) -> tuple[str, Formula]:
    for _ in range(max_attempts):
        tree = sample_formula(structure, ranges, rng)
        text = to_text(tree)
        if text not in taken:
            if horizon(tree) > ranges.max_horizon:  # the sampler's contract; a failure here is a bug
                raise AssertionError(f"sampled formula exceeds the horizon {ranges.max_horizon}: {text}")
            return text, tree
    raise BankError(
        f"no new distinct {split} formula for structure {structure.id} ({structure.name}) after {max_attempts} draws:"
        " the parameter ranges are too narrow for the requested count (widen the threshold ranges, allow more"
        " threshold decimals or a longer horizon, or ask for fewer formulas per structure)"
    )
