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

from dataclasses import dataclass

import pandas as pd
import pyarrow as pa

from lvla.errors import ParamsError
from lvla.seeds import rng_for
from lvla.stl.parser import to_text
from lvla.stl.syntax import horizon, size
from lvla.stl.tables import BANK_SCHEMA
from lvla.stl.templates import STRUCTURES, SamplerRanges, held_out_structures, sample_formula


class BankError(ParamsError):
    """The sampler could not produce the requested distinct formulas."""


@dataclass(frozen=True)
class BankCounts:
    """Formulas per structure for each split."""

    train: int
    unseen_parameter: int
    unseen_structure: int


def build_bank(
    counts: BankCounts, n_held_out: int, ranges: SamplerRanges, seed: int, max_attempts: int = 50
) -> pd.DataFrame:
    """Sample the bank; one row per formula, columns as :data:`BANK_SCHEMA`."""
    held_out = set(held_out_structures(n_held_out, rng_for(seed, "formulas", "held_out")))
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


def build_bank_for(section, signals: tuple[str, ...], seed: int) -> pd.DataFrame:  # noqa: ANN001
    """:func:`build_bank` from a ``formulas`` params section (:class:`lvla.config.FormulasConfig`)."""
    ranges = SamplerRanges(
        signals=tuple(signals),
        thresholds=dict(section.thresholds),
        max_horizon=section.max_horizon,
        min_window=section.min_window,
        decimals=section.threshold_decimals,
    )
    counts = BankCounts(**section.per_structure.model_dump())
    return build_bank(counts, section.held_out_structures, ranges, seed, section.max_attempts)


def _draw_distinct(structure, ranges, rng, taken, max_attempts, split):  # noqa: ANN001, ANN202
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
